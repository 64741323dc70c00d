using System;

namespace DroneCine.Smoke
{
    public static class SafetySmoke
    {
        static Context StudioContext() { return RoadmapSmoke.Studio(); }

        [Smoke] public static void SettingsRoundTripAndBadValuesAreRefused()
        {
            using (var ctx = StudioContext())
            {
                var s = ctx.Safety;
                Assert.Near(s.Margin, 0.2, 1e-12, "default margin");
                Assert.True(s.Horizon >= 2, "default horizon >= 2 s");
                s.Margin = 0.4;
                s.Horizon = 3;
                ctx.Safety = s;
                Assert.Near(ctx.Safety.Margin, 0.4, 1e-12, "margin kept");
                s.Horizon = double.NaN;
                var e = Assert.Throws(Status.InvalidArgument, () => { ctx.Safety = s; }, "NaN horizon");
                Assert.True(e.Message.Contains("horizon"), "the sentence names the horizon: " + e.Message);
                Assert.Near(ctx.Safety.Horizon, 3, 1e-12, "a refused setting leaves the old one");
            }
        }

        [Smoke] public static void StepReportsClearanceToAnApproachingObstacle()
        {
            using (var ctx = StudioContext())
            {
                var st = new DroneState();
                st.Position = new Vec3(7, 4, 1.5);
                var drone = ctx.AddDrone(DroneSettings.Default(), st);
                var desc = ObstacleDesc.Default();
                desc.Centre = new Vec3(5, 4, 1.5);
                desc.Radius = 0.3;
                var ob = ctx.AddObstacle(desc);
                ctx.SetObstaclePose(ob, new Vec3(5, 4, 1.5), 0, new Vec3(1.0, 0, 0));
                ctx.Step(1.0 / 30, new[] { new TrackedDrone(drone, st, 0) });
                var o = ctx.StepResult(drone);
                Assert.Near(o.ClearanceObstacles, 1.7, 1e-6, "centre to the sphere's surface");
                Assert.True(o.MinClearance <= o.ClearanceObstacles, "min over kinds");
                Assert.True((o.SafetyFlags & SafetyFlags.Dodging) != 0, "an obstacle predicted at the hold point: dodging");
                Assert.True(o.ThreatKind == (int)HazardKind.Obstacle, "the threat is the obstacle");
            }
        }
    }
}
