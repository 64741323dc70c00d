using System;
using System.Diagnostics;
using System.IO;
using System.Threading;

namespace DroneCine.Smoke
{
    // The director's planning mode from C#: by default Step never plans (a worker does, and
    // the drone holds until the plan lands); settings round-trip and bad values throw.
    public static class PlanningSmoke
    {
        [Smoke] public static void StepDoesNotWaitAndThePlanLandsLater()
        {
            using (var ctx = new Context())
            {
                var s = SceneSettings.Default();
                s.HasFloor = 1;
                s.FloorZ = 0;
                ctx.LoadScene(Path.Combine(Program.Samples, "scenes/studio.obj"), s);
                Assert.True(ctx.DirectorSettings.Synchronous == 0, "asynchronous by default");
                var start = new DroneState();
                start.Position = new Vec3(7, 1.2, 1.4);
                var drone = ctx.AddDrone(start);
                var a = ctx.AddTarget(new Vec3(6, 7, 1.6), 0);
                var b = ctx.AddTarget(new Vec3(8, 7, 1.6), 0);
                ctx.RequestFraming(drone, ViewRequest.Of(a, b));
                var tracked = new[] { new TrackedDrone(drone, start, 0) };
                ctx.Step(1.0 / 30, tracked);
                var o = ctx.StepResult(drone);
                Assert.True(o.PlanPending == 1 && o.Replanned == 0, "the requesting step only queues the plan");
                var clock = Stopwatch.StartNew();
                while (o.PlanPending == 1 && clock.Elapsed.TotalSeconds < 20)
                {
                    Thread.Sleep(2);
                    ctx.Step(1.0 / 30, tracked);
                    o = ctx.StepResult(drone);
                }
                Assert.True(o.PlanPending == 0 && o.Replans == 1, "the plan landed: replans " + o.Replans);
                var st = ctx.PlanningStats;
                Assert.True(st.Requested == 1 && st.Adopted == 1 && st.Pending == 0,
                            "stats " + st.Requested + "/" + st.Adopted + "/" + st.Pending);
            }
        }

        [Smoke] public static void SettingsRoundTripAndRefuseBadValues()
        {
            using (var ctx = new Context())
            {
                var d = DirectorSettings.Default();
                Assert.Near(d.MaxScreenX, 0.9, 1e-12, "default max screen x");
                Assert.Near(d.FrustumFarClip, 40, 1e-12, "default far clip");
                Assert.Near(d.DronePrediction, 1, 1e-12, "default drone prediction (last field)");
                d.PlannerThreads = 2;
                d.Synchronous = 1;
                ctx.DirectorSettings = d;
                Assert.True(ctx.DirectorSettings.PlannerThreads == 2 && ctx.DirectorSettings.Synchronous == 1, "round trip");
                d.PlannerThreads = 99;
                var e = Assert.Throws(Status.InvalidArgument, () => ctx.DirectorSettings = d, "99 threads");
                Assert.True(e.Message.Contains("planner_threads"), "names the field: " + e.Message);
            }
        }
    }
}
