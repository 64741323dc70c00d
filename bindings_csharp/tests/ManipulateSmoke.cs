using System;
using System.Collections.Generic;

namespace DroneCine.Smoke
{
    public static class ManipulateSmoke
    {
        static readonly Vec3 A = new Vec3(8, 10, 1.7), B = new Vec3(12, 10, 1.7);

        // A 20 x 20 m floor slab (top at z = 0), 5 m ceiling, plus optional boxes.
        static Context Room(params double[][] boxes)
        {
            var v = new List<double>();
            var f = new List<int>();
            Action<double, double, double, double, double, double> box = (x0, y0, z0, x1, y1, z1) =>
            {
                int b = v.Count / 3;
                for (int i = 0; i < 8; ++i) { v.Add((i & 1) != 0 ? x1 : x0); v.Add((i & 2) != 0 ? y1 : y0); v.Add((i & 4) != 0 ? z1 : z0); }
                int[,] q = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
                for (int k = 0; k < 6; ++k) { f.Add(b + q[k, 0]); f.Add(b + q[k, 1]); f.Add(b + q[k, 2]); f.Add(b + q[k, 0]); f.Add(b + q[k, 2]); f.Add(b + q[k, 3]); }
            };
            box(0, 0, -0.1, 20, 20, 0);
            foreach (var bx in boxes) box(bx[0], bx[1], bx[2], bx[3], bx[4], bx[5]);
            var s = SceneSettings.Default();
            s.HasCeiling = 1; s.CeilingZ = 5;
            var ctx = new Context();
            ctx.LoadScene(v.ToArray(), f.ToArray(), s);
            return ctx;
        }

        static ManipulationPose LookingAt(Vec3 p, Vec3 at)
        {
            double dx = at.X - p.X, dy = at.Y - p.Y, dz = at.Z - p.Z, n = Math.Sqrt(dx * dx + dy * dy + dz * dz);
            return new ManipulationPose(p, Math.Atan2(-dx / n, dy / n), Math.Asin(dz / n));
        }

        static double Dist(Vec3 a, Vec3 b)
        {
            return Math.Sqrt((a.X - b.X) * (a.X - b.X) + (a.Y - b.Y) * (a.Y - b.Y) + (a.Z - b.Z) * (a.Z - b.Z));
        }

        static Manipulation Request(ManipulationKind kind, ManipulationPose start, Vec2 value)
        {
            var m = Manipulation.Default();
            m.Kind = kind;
            m.TargetCount = 2;
            m.TargetA = A;
            m.TargetB = B;
            m.FovH = 80 * Math.PI / 180;
            m.TiltMin = -Math.PI / 3;
            m.TiltMax = Math.PI / 6;
            m.Start = start;
            m.Previous = start;
            m.Value = value;
            return m;
        }

        static Vec2 ScreenOf(Context ctx, Manipulation m, ManipulationPose p, Vec3 target)
        {
            var cam = Camera.Default();
            cam.FovH = m.FovH;
            cam.Aspect = m.Aspect;
            bool[] front;
            var s = ctx.Project(cam, new DronePose(p.Position, p.Yaw, p.Tilt), new[] { target }, out front);
            Assert.True(front[0], "target in front of the camera");
            return s[0];
        }

        [Smoke] public static void DefaultIsAnIdentityDolly()
        {
            var m = Manipulation.Default();
            Assert.True(m.Size == System.Runtime.InteropServices.Marshal.SizeOf(typeof(Manipulation)), "size matches the C struct: " + m.Size);
            Assert.True(m.Kind == ManipulationKind.Dolly, "default kind");
            Assert.Near(m.Value.X, 1.0, 0, "ratio 1");
            Assert.True(Context.ManipulationKindName(ManipulationKind.GimbalTilt) == "gimbal_tilt", "kind name");
        }

        [Smoke] public static void DollyAndItsInverseRoundTrip()
        {
            using (var ctx = Room())
            {
                var q0 = LookingAt(new Vec3(10, 4, 2.2), new Vec3(10, 10, 1.7));
                var m = Request(ManipulationKind.Dolly, q0, new Vec2(1.25, 0));
                m.Selected = 1;
                var r = ctx.Manipulate(m);
                Assert.True(r.Moved == 1 && r.Blocked == 0 && r.Exact == 1, "moved freely and exactly");
                Assert.Near(Dist(r.Pose.Position, B), Dist(q0.Position, B) / 1.25, 1e-9, "distance to B / 1.25");
                var s0 = ScreenOf(ctx, m, q0, B);
                var s1 = ScreenOf(ctx, m, r.Pose, B);
                Assert.Near(s1.X, s0.X, 1e-9, "B stays on screen (x)");
                Assert.Near(s1.Y, s0.Y, 1e-9, "B stays on screen (y)");
                var back = Request(ManipulationKind.Dolly, r.Pose, new Vec2(1 / 1.25, 0));
                back.Selected = 1;
                var r2 = ctx.Manipulate(back);
                Assert.Near(Dist(r2.Pose.Position, q0.Position), 0, 1e-9, "the inverse returns to the start");
            }
        }

        [Smoke] public static void PositionPutsTheTargetWhereItIsDropped()
        {
            using (var ctx = Room())
            {
                var q0 = LookingAt(new Vec3(10, 3, 2.5), new Vec3(10, 10, 1.7));
                var m = Request(ManipulationKind.Position, q0, new Vec2(0, 0));
                var a0 = ScreenOf(ctx, m, q0, A);
                m.Value = new Vec2(a0.X - 0.05, a0.Y + 0.02);
                var r = ctx.Manipulate(m);
                Assert.True(r.Moved == 1, "moved");
                Assert.True(r.ControlSpace >= (int)CameraRegion.ExternalA && r.ControlSpace <= (int)CameraRegion.ExternalB, "control space " + r.ControlSpace);
                var a1 = ScreenOf(ctx, m, r.Pose, A);
                Assert.Near(a1.X, m.Value.X, 1e-6, "A at the drop point (x)");
                Assert.Near(a1.Y, m.Value.Y, 1e-6, "A at the drop point (y)");
            }
        }

        [Smoke] public static void WallPushesAndBlockKeepsPrevious()
        {
            using (var ctx = Room(new[] { 0.0, 5.5, 0, 20, 5.7, 5 }))
            {
                // Along A + t (q0 - A), y = 10 - 3t: ratio 0.68 asks for y = 5.59, inside the wall.
                var q0 = LookingAt(new Vec3(10, 7, 2.0), new Vec3(10, 10, 1.7));
                var m = Request(ManipulationKind.Dolly, q0, new Vec2(0.68, 0));
                var r = ctx.Manipulate(m);
                Assert.True(r.Pushed == 1 && r.Blocked == 0, "pushed");
                Assert.True(r.Pose.Position.Y > 5.7 + 0.3, "in front of the wall: " + r.Pose.Position);
                Assert.True(ctx.Clearance(r.Pose.Position) >= 0.3, "drone radius clear");
            }
            using (var ctx = Room(new[] { 12.9, 0, 0, 20, 20, 5 }))
            {
                // Dollying out from B towards +x runs into a block that reaches the bounds.
                var m = Request(ManipulationKind.Dolly, LookingAt(new Vec3(12.85, 10, 1.7), A), new Vec2(0.5, 0));
                m.Selected = 1;
                m.Previous = LookingAt(new Vec3(10, 13, 1.7), new Vec3(10, 10, 1.7));
                var r = ctx.Manipulate(m);
                Assert.True(r.Blocked == 1 && r.Moved == 0, "blocked");
                Assert.Near(Dist(r.Pose.Position, m.Previous.Position), 0, 0, "pose is previous");
                Assert.Near(r.Pose.Yaw, m.Previous.Yaw, 0, "yaw is previous");
            }
        }

        [Smoke] public static void BadInputGivesSentencesAndContextStaysUsable()
        {
            using (var ctx = new Context())
            {
                var q0 = LookingAt(new Vec3(10, 4, 2.2), new Vec3(10, 10, 1.7));
                var m = Request(ManipulationKind.Dolly, q0, new Vec2(1.1, 0));
                Assert.Throws(Status.NoScene, () => ctx.Manipulate(m), "no scene");
            }
            using (var ctx = Room())
            {
                var q0 = LookingAt(new Vec3(10, 4, 2.2), new Vec3(10, 10, 1.7));
                var m = Request(ManipulationKind.Dolly, q0, new Vec2(1.1, 0));
                var bad = m;
                bad.Kind = (ManipulationKind)9;
                var e = Assert.Throws(Status.InvalidArgument, () => ctx.Manipulate(bad), "unknown kind");
                Assert.True(e.Message.Contains("m->kind"), "names the field: " + e.Message);
                bad = m;
                bad.Start.Yaw = double.NaN;
                e = Assert.Throws(Status.InvalidArgument, () => ctx.Manipulate(bad), "NaN yaw");
                Assert.True(e.Message.Contains("m->start.yaw"), "names the field: " + e.Message);
                var unsized = new Manipulation();
                Assert.Throws(Status.BadSettings, () => ctx.Manipulate(unsized), "not from Default()");
                bad = m;
                bad.Value = new Vec2(-1, 0);
                Assert.Throws(Status.InvalidArgument, () => ctx.Manipulate(bad), "negative dolly ratio");
                var r = ctx.Manipulate(m);
                Assert.True(r.Moved == 1, "still usable after errors");
            }
        }
    }
}
