// UnityFrame against cases computed by hand from Unity's documented conventions (left-handed,
// y up, z forward, yaw +90 faces +x, pitch > 0 looks down) and dronecine's (conventions.md).
using System;

namespace DroneCine.Smoke
{
    public static class UnityFrameSmoke
    {
        const double Deg = Math.PI / 180;

        // Unity's Quaternion.Euler(pitch, yaw, roll): roll about z, then pitch about x, then yaw about y.
        static UnityQuaternion Euler(double pitchDeg, double yawDeg, double rollDeg)
        {
            return Mul(Mul(Axis(0, 1, 0, yawDeg * Deg), Axis(1, 0, 0, pitchDeg * Deg)), Axis(0, 0, 1, rollDeg * Deg));
        }

        static UnityQuaternion Axis(double x, double y, double z, double a)
        {
            double s = Math.Sin(a / 2);
            return new UnityQuaternion((float)(x * s), (float)(y * s), (float)(z * s), (float)Math.Cos(a / 2));
        }

        static UnityQuaternion Mul(UnityQuaternion a, UnityQuaternion b)
        {
            return new UnityQuaternion(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                                       a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
        }

        static Vec2 ScreenOf(Context ctx, UnityVector3 camera, UnityQuaternion rotation, UnityVector3 target)
        {
            double yaw, tilt, roll;
            UnityFrame.ToDronecine(rotation, out yaw, out tilt, out roll);
            var pose = new DronePose(UnityFrame.ToDronecine(camera), yaw, tilt);
            pose.Roll = roll;
            var cam = Camera.Default();
            cam.FovH = 90 * Deg;
            bool[] front;
            var s = ctx.Project(cam, pose, new[] { UnityFrame.ToDronecine(target) }, out front);
            Assert.True(front[0], "target in front of the camera");
            return s[0];
        }

        [Smoke] public static void PointsSwapYAndZ()
        {
            var p = UnityFrame.ToDronecine(new UnityVector3(1, 2, 3));
            Assert.Near(p.X, 1, 0, "x stays right");
            Assert.Near(p.Y, 3, 0, "Unity forward z is dronecine Y");
            Assert.Near(p.Z, 2, 0, "Unity up y is dronecine Z");
            var u = UnityFrame.ToUnity(p);
            Assert.True(u.x == 1 && u.y == 2 && u.z == 3, "round trip " + u);
        }

        [Smoke] public static void UnityYaw90FacesUnityPlusX()
        {
            double yaw, tilt, roll;
            UnityFrame.ToDronecine(Euler(0, 90, 0), out yaw, out tilt, out roll);
            Assert.Near(yaw, -Math.PI / 2, 1e-6, "yaw");
            Assert.Near(tilt, 0, 1e-6, "tilt");
            Assert.Near(roll, 0, 1e-6, "roll");
            // dronecine forward (-sin yaw, cos yaw) = (1, 0): +X, which is Unity's +x.
            Assert.Near(-Math.Sin(yaw), 1, 1e-6, "forward x");
            Assert.Near(UnityFrame.YawToDronecine(90), -Math.PI / 2, 1e-12, "facing yaw");
            Assert.Near(UnityFrame.YawToUnity(-Math.PI / 2), 90, 1e-9, "facing yaw back");
        }

        [Smoke] public static void UnityPitchDownIsNegativeTilt()
        {
            double yaw, tilt, roll;
            UnityFrame.ToDronecine(Euler(30, 0, 0), out yaw, out tilt, out roll);
            Assert.Near(tilt, -30 * Deg, 1e-6, "pitch 30 (down) is tilt -30");
            Assert.Near(yaw, 0, 1e-6, "yaw");
            UnityFrame.ToDronecine(Euler(-20, 45, 10), out yaw, out tilt, out roll);
            Assert.Near(yaw, -45 * Deg, 1e-6, "yaw of a combined rotation");
            Assert.Near(tilt, 20 * Deg, 1e-6, "tilt of a combined rotation");
            Assert.Near(roll, -10 * Deg, 1e-6, "roll of a combined rotation");
        }

        [Smoke] public static void RotationRoundTrips()
        {
            var rnd = new Random(3);
            for (int i = 0; i < 200; ++i)
            {
                double yaw = (rnd.NextDouble() * 2 - 1) * Math.PI, tilt = (rnd.NextDouble() * 2 - 1) * 1.4, roll = (rnd.NextDouble() * 2 - 1) * 1.5;
                var q = UnityFrame.ToUnity(yaw, tilt, roll);
                var e = Euler(-tilt / Deg, -yaw / Deg, -roll / Deg);
                double dot = Math.Abs(q.x * e.x + q.y * e.y + q.z * e.z + q.w * e.w);
                Assert.Near(dot, 1, 1e-5, "ToUnity is Unity's Euler(-tilt, -yaw, -roll)");
                double y2, t2, r2;
                UnityFrame.ToDronecine(q, out y2, out t2, out r2);
                Assert.Near(Math.IEEERemainder(y2 - yaw, 2 * Math.PI), 0, 1e-5, "yaw round trip");
                Assert.Near(t2, tilt, 1e-5, "tilt round trip");
                Assert.Near(r2, roll, 1e-5, "roll round trip");
            }
        }

        [Smoke] public static void StraightDownKeepsTheHeadingInYaw()
        {
            double yaw, tilt, roll;
            UnityFrame.ToDronecine(Euler(90, 30, 0), out yaw, out tilt, out roll);
            Assert.Near(tilt, -Math.PI / 2, 1e-3, "straight down");
            Assert.Near(yaw, -30 * Deg, 1e-3, "heading kept");
            UnityFrame.ToDronecine(Euler(-90, 30, 0), out yaw, out tilt, out roll);
            Assert.Near(tilt, Math.PI / 2, 1e-3, "straight up");
            Assert.Near(yaw, -30 * Deg, 1e-3, "heading kept looking up");
        }

        [Smoke] public static void TargetOnUnitysRightIsOnTheScreensRight()
        {
            using (var ctx = new Context())
            {
                // Camera at eye height looking along Unity +z; target 1 m right, 5 m ahead:
                // x_s = (1 / 5) / tan(45 deg) = +0.2, on the centre line vertically.
                var s = ScreenOf(ctx, new UnityVector3(0, 1.5f, 0), UnityQuaternion.Identity, new UnityVector3(1, 1.5f, 5));
                Assert.Near(s.X, 0.2, 1e-6, "screen x (right)");
                Assert.Near(s.Y, 0.0, 1e-6, "screen y");
                // Turned to Unity +x (yaw 90), its right is Unity -z.
                s = ScreenOf(ctx, new UnityVector3(0, 1.5f, 0), Euler(0, 90, 0), new UnityVector3(5, 1.5f, -1));
                Assert.Near(s.X, 0.2, 1e-6, "screen x after yaw 90");
                // Above the camera in Unity (y up) is up on the screen.
                s = ScreenOf(ctx, new UnityVector3(0, 1.5f, 0), UnityQuaternion.Identity, new UnityVector3(0, 2.5f, 5));
                Assert.True(s.Y > 0.1, "higher in Unity is higher on screen: " + s.Y);
            }
        }

        [Smoke] public static void UnityMeshLoadsWithLeftHandedUpAxis()
        {
            using (var ctx = new Context())
            {
                // A 10 m floor quad and a 1 m box 4 m ahead, in Unity's coordinates.
                var xyz = new double[] { -5, 0, -5, 5, 0, -5, 5, 0, 5, -5, 0, 5,   -0.5, 0, 3.5, 0.5, 0, 3.5, 0.5, 1, 3.5, -0.5, 1, 3.5 };
                var idx = new int[] { 0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6 };
                var s = SceneSettings.Default();
                s.UpAxis = UpAxis.YLeft;
                ctx.LoadScene(xyz, idx, s);
                var info = ctx.SceneInfo;
                Assert.Near(info.BoundsMax.Y, 5, 1e-12, "Unity +z is dronecine +Y");
                Assert.Near(info.BoundsMax.Z, 1, 1e-12, "Unity +y is dronecine +Z");
                // A ray from 2 m up, straight down, hits the floor from above: normal +Z.
                var hit = ctx.Raycast(new Vec3(-3, -3, 2), new Vec3(0, 0, -1), 10);
                Assert.True(hit.Hit == 1, "floor hit");
                Assert.Near(Math.Abs(hit.Normal.Z), 1, 1e-9, "floor normal vertical");
                // The wall stands at Unity z = 3.5, dronecine Y = 3.5.
                hit = ctx.Raycast(new Vec3(0, 0, 0.5), new Vec3(0, 1, 0), 10);
                Assert.Near(hit.Distance, 3.5, 1e-9, "wall ahead");
                s.UpAxis = (UpAxis)7;
                Assert.Throws(Status.InvalidArgument, () => ctx.LoadScene(xyz, idx, s), "unknown up axis");
            }
        }
    }
}
