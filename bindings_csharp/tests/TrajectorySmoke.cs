using System;

namespace DroneCine.Smoke
{
    public static class TrajectorySmoke
    {
        static Vec3[] Keys()
        {
            return new[] { new Vec3(0, 0, 1.5), new Vec3(2, 1, 1.5), new Vec3(4, -1, 2), new Vec3(6, 1, 1.5), new Vec3(8, 0, 1.5) };
        }

        static Portal[] Portals(Vec3[] k)
        {
            var p = new Portal[k.Length];
            for (int i = 0; i < k.Length; ++i) p[i] = new Portal { Centre = k[i], Normal = new Vec3(1, 0, 0), Radius = 0.6, SphereA = -1, SphereB = -1 };
            return p;
        }

        [Smoke] public static void SmoothsInsidePortalsAndLowersJerk()
        {
            using (var ctx = new Context())
            {
                var k = Keys();
                var id = ctx.SmoothTrajectory(k, Portals(k));
                var info = ctx.TrajectoryInfo(id);
                Assert.True(info.Status == SmoothStatus.Optimal, "optimal, got " + info.Status);
                Assert.True(info.JerkOptimised < info.JerkInterpolating, "jerk lowered");
                double[] times;
                var pts = ctx.TrajectoryKeyPoints(id, out times);
                Assert.True(pts.Length == k.Length, "one key point per input");
                for (int i = 1; i + 1 < k.Length; ++i)
                {
                    Assert.Near(pts[i].X, k[i].X, 1e-6, "key point stays in its portal plane");
                    double r = Math.Sqrt((pts[i].Y - k[i].Y) * (pts[i].Y - k[i].Y) + (pts[i].Z - k[i].Z) * (pts[i].Z - k[i].Z));
                    Assert.True(r <= 0.6 + 1e-6, "key point within radius");
                }
                var end = ctx.Evaluate(id, info.Duration);
                Assert.Near(end.Position.X, 8, 1e-6, "ends at the last point");
                var samples = ctx.SampleTrajectory(id, 50);
                foreach (var s in samples) Assert.True(Math.Sqrt(s.Velocity.X * s.Velocity.X + s.Velocity.Y * s.Velocity.Y + s.Velocity.Z * s.Velocity.Z) <= 3.0 * 1.01, "speed limit");
                ctx.DestroyTrajectory(id);
                Assert.Throws(Status.UnknownId, () => ctx.TrajectoryInfo(id), "destroyed id is stale");
            }
        }

        [Smoke] public static void IpoptAndTheInteriorPointAgree()
        {
            using (var ctx = new Context())
            {
                var k = Keys();
                var s = TrajectorySettings.Default();
                Assert.True(s.Solver == SmoothSolver.InteriorPoint, "interior point by default");
                var fast = ctx.TrajectoryInfo(ctx.SmoothTrajectory(k, Portals(k), s));
                s.Solver = SmoothSolver.Ipopt;
                var reference = ctx.TrajectoryInfo(ctx.SmoothTrajectory(k, Portals(k), s));
                Assert.True(reference.Status == SmoothStatus.Optimal, "Ipopt optimal, got " + reference.Status);
                Assert.Near(fast.JerkOptimised, reference.JerkOptimised, 1e-4 * reference.JerkOptimised, "same optimum");
                s.Solver = (SmoothSolver)7;
                Assert.Throws(Status.InvalidArgument, () => ctx.SmoothTrajectory(k, Portals(k), s), "unknown solver refused");
            }
        }

        [Smoke] public static void FollowsAndControls()
        {
            using (var ctx = new Context())
            {
                var k = Keys();
                var id = ctx.SmoothTrajectory(k, null);
                var f = ctx.CreateFollower(id, FollowerSettings.Default());
                var g = ctx.FollowStep(f, 0.1, k[0], 1.0, FollowInput.Speed);
                Assert.True(g.GoalU > 0 && g.Speed > 0, "goal moves ahead");
                // A drone already flying takes up the curve at its speed (0.8 + at most 1 m/s^2 * 0.1 s).
                var flying = FollowerSettings.Default();
                Assert.True(flying.InitialSpeed == 0, "default initial speed is 0");
                flying.InitialSpeed = 0.8;
                var g2 = ctx.FollowStep(ctx.CreateFollower(id, flying), 0.1, k[0], 1.0, FollowInput.Speed);
                Assert.True(Math.Abs(g2.Speed - 0.9) < 1e-9, "starts from the initial speed, got " + g2.Speed);
                flying.InitialSpeed = -1;
                Assert.Throws(Status.InvalidArgument, () => ctx.CreateFollower(id, flying), "negative initial speed");
                var state = new DroneState { Position = k[0] };
                var reference = new Reference { Position = new Vec3(k[0].X + 0.5, k[0].Y, k[0].Z) };
                var cmd = ctx.ControllerStep(ControllerSettings.Default(), state, reference);
                Assert.True(cmd.Roll > 0 && Math.Abs(cmd.Roll) <= 1, "tilts right towards +X at yaw 0");
                Assert.Throws(Status.InvalidArgument, () => ctx.FollowStep(f, -1, k[0], 1.0, FollowInput.Speed), "negative dt");
                var bad = TrajectorySettings.Default();
                bad.MaxSpeed = -1;
                Assert.Throws(Status.InvalidArgument, () => ctx.SmoothTrajectory(k, null, bad), "negative speed limit");
                // A curve for a drone already flying leaves with its velocity.
                var moving = TrajectorySettings.Default();
                moving.StartVelocity = new Vec3(0.5, 0.2, 0);
                var s0 = ctx.Evaluate(ctx.SmoothTrajectory(k, null, moving), 0);
                Assert.True(Math.Abs(s0.Velocity.X - 0.5) < 1e-9 && Math.Abs(s0.Velocity.Y - 0.2) < 1e-9, "start velocity kept");
                moving.StartVelocity = new Vec3(0, 2 * moving.MaxSpeed, 0);
                Assert.Throws(Status.InvalidArgument, () => ctx.SmoothTrajectory(k, null, moving), "start faster than the limit");
                bad = new TrajectorySettings();
                Assert.Throws(Status.BadSettings, () => ctx.SmoothTrajectory(k, null, bad), "settings not from Default()");
            }
        }
    }
}
