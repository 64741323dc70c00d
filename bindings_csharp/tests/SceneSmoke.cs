using System;
using System.IO;

namespace DroneCine.Smoke
{
    public static class SceneSmoke
    {
        static string Studio { get { return Path.Combine(Program.Samples, "scenes/studio.obj"); } }

        // A 10 x 10 x 0.1 floor slab plus a 1 m cube at (5, 5, 0.5).
        static void FloorAndCube(out double[] xyz, out int[] idx)
        {
            var v = new System.Collections.Generic.List<double>();
            var f = new System.Collections.Generic.List<int>();
            Action<double, double, double, double, double, double> box = (x0, y0, z0, x1, y1, z1) =>
            {
                int b = v.Count / 3;
                for (int i = 0; i < 8; ++i) { v.Add((i & 1) != 0 ? x1 : x0); v.Add((i & 2) != 0 ? y1 : y0); v.Add((i & 4) != 0 ? z1 : z0); }
                int[,] q = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
                for (int k = 0; k < 6; ++k) { f.Add(b + q[k, 0]); f.Add(b + q[k, 1]); f.Add(b + q[k, 2]); f.Add(b + q[k, 0]); f.Add(b + q[k, 2]); f.Add(b + q[k, 3]); }
            };
            box(0, 0, -0.1, 10, 10, 0);
            box(4.5, 4.5, 0, 5.5, 5.5, 1);
            xyz = v.ToArray();
            idx = f.ToArray();
        }

        [Smoke] public static void AbiVersionMatches()
        {
            Context.CheckAbi();
            Assert.True(Context.Version.Length > 0, "version string");
        }

        [Smoke] public static void LoadsStudioAndReportsBounds()
        {
            using (var ctx = new Context())
            {
                ctx.LoadScene(Studio);
                var info = ctx.SceneInfo;
                Assert.True(info.TriangleCount > 0, "triangles");
                Assert.Near(info.BoundsMax.Z, 4.0, 1e-9, "studio height");
            }
        }

        [Smoke] public static void RaycastAndClearanceOnArrays()
        {
            using (var ctx = new Context())
            {
                double[] xyz; int[] idx;
                FloorAndCube(out xyz, out idx);
                var s = SceneSettings.Default();
                s.HasCeiling = 1; s.CeilingZ = 3;
                ctx.LoadScene(xyz, idx, s);
                var hit = ctx.Raycast(new Vec3(5, 0, 0.5), new Vec3(0, 1, 0), 100);
                Assert.True(hit.Hit == 1, "ray hits the cube");
                Assert.True(hit.Kind == HitKind.Mesh && hit.Triangle >= 0 && hit.Obstacle.IsNone, "a mesh hit names its triangle");
                var d = ObstacleDesc.Default();
                d.Centre = new Vec3(2, 5, 0.5); d.Radius = 0.25;
                var ob = ctx.AddObstacle(d);
                var oh = ctx.Raycast(new Vec3(2, 1, 0.5), new Vec3(0, 1, 0), 100);
                Assert.True(oh.Kind == HitKind.Obstacle && oh.Obstacle.Equals(ob) && oh.Triangle == -1, "an obstacle hit names its id");
                Assert.True(ctx.IsValid(ob) && !ctx.IsValid(ObstacleId.None), "obstacle validity");
                ctx.RemoveObstacle(ob);
                Assert.True(!ctx.IsValid(ob), "a removed obstacle id is not valid");
                var miss = ctx.Raycast(new Vec3(5, 1, 2), new Vec3(0, 0, 1), 0.5);
                Assert.True(miss.Kind == HitKind.None && miss.Triangle == -1, "a miss is HitKind.None");
                // sizeof(dc_ray_hit) 80, offsetof triangle 64, obstacle 68 (gcc, x86-64).
                Assert.True(System.Runtime.InteropServices.Marshal.SizeOf(typeof(RayHit)) == 80 &&
                            System.Runtime.InteropServices.Marshal.OffsetOf(typeof(RayHit), "Triangle").ToInt32() == 64 &&
                            System.Runtime.InteropServices.Marshal.OffsetOf(typeof(RayHit), "Obstacle").ToInt32() == 68, "RayHit layout");
                Assert.True(Context.StatusName(Status.Io) == "DC_ERROR_IO" && Context.StatusName((Status)999) == "DC_STATUS_UNKNOWN", "status names");
                Assert.Near(hit.Distance, 4.5, 1e-4, "distance to cube face");
                Assert.Near(ctx.Clearance(new Vec3(5, 4.0, 0.8)), 0.5, 1e-6, "clearance to the cube face");
                Assert.True(!ctx.SegmentVisible(new Vec3(5, 2, 0.5), new Vec3(5, 8, 0.5)), "cube blocks the segment");
                Assert.True(ctx.SphereCollides(new Vec3(5, 5, 0.5), 0.1), "sphere inside the cube collides");
            }
        }

        [Smoke] public static void ObstaclesChangeQueriesAndStaleIdsFail()
        {
            using (var ctx = new Context())
            {
                double[] xyz; int[] idx;
                FloorAndCube(out xyz, out idx);
                ctx.LoadScene(xyz, idx, SceneSettings.Default());
                var d = ObstacleDesc.Default();
                d.Centre = new Vec3(2, 2, 2.0);
                d.Radius = 0.5;
                var id = ctx.AddObstacle(d);
                Assert.True(ctx.ObstacleCount == 1, "one obstacle");
                Assert.Near(ctx.Clearance(new Vec3(2, 3, 2.0)), 0.5, 1e-9, "clearance to the sphere");
                ctx.SetObstaclePose(id, new Vec3(8, 8, 2.0), 0, new Vec3(0.5, 0, 0));
                Assert.True(ctx.Clearance(new Vec3(2, 3, 2.0)) > 1.0, "moved away");
                ctx.RemoveObstacle(id);
                Assert.Throws(Status.UnknownId, () => ctx.RemoveObstacle(id), "stale id");
                // The context keeps working after the error.
                Assert.True(ctx.ObstacleCount == 0, "still usable");
            }
        }

        [Smoke] public static void BadInputGivesSentences()
        {
            using (var ctx = new Context())
            {
                var e = Assert.Throws(Status.Io, () => ctx.LoadScene("/no/such/file.obj"), "missing file");
                Assert.True(e.Message.Contains("/no/such/file.obj"), "message names the file: " + e.Message);
                Assert.Throws(Status.NoScene, () => ctx.Clearance(new Vec3(0, 0, 0)), "no scene");
                var s = SceneSettings.Default();
                s.Scale = 0;
                Assert.Throws(Status.InvalidArgument, () => ctx.LoadScene(Studio, s), "zero scale");
                var bad = new SceneSettings();
                Assert.Throws(Status.BadSettings, () => ctx.LoadScene(Studio, bad), "settings not from default");
            }
        }

        [Smoke] public static void DisposeTwiceIsHarmless()
        {
            var ctx = new Context();
            ctx.Dispose();
            ctx.Dispose();
            bool threw = false;
            try { var unused = ctx.ObstacleCount; } catch (ObjectDisposedException) { threw = true; }
            Assert.True(threw, "use after dispose is an ObjectDisposedException");
        }
    }
}
