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

        // WaitForPlans makes the asynchronous mode repeatable: the plan lands in the next Step.
        [Smoke] public static void WaitForPlansLandsThePlanInTheNextStep()
        {
            using (var ctx = new Context())
            {
                var s = SceneSettings.Default();
                s.HasFloor = 1;
                s.FloorZ = 0;
                ctx.LoadScene(Path.Combine(Program.Samples, "scenes/studio.obj"), s);
                var start = new DroneState();
                start.Position = new Vec3(7, 1.2, 1.4);
                var drone = ctx.AddDrone(start);
                var a = ctx.AddTarget(new Vec3(6, 7, 1.6), 0);
                var b = ctx.AddTarget(new Vec3(8, 7, 1.6), 0);
                ctx.RequestFraming(drone, ViewRequest.Of(a, b));
                var tracked = new[] { new TrackedDrone(drone, start, 0) };
                ctx.Step(1.0 / 30, tracked);
                Assert.True(ctx.StepResult(drone).PlanPending == 1, "queued by the requesting step");
                ctx.WaitForPlans(30);
                ctx.Step(1.0 / 30, tracked);
                var o = ctx.StepResult(drone);
                Assert.True(o.PlanPending == 0 && o.Replanned == 1, "taken up by the next step");
                Assert.Throws(Status.InvalidArgument, () => ctx.WaitForPlans(0), "a zero timeout");
            }
        }

        [Smoke] public static void SettingsRoundTripAndRefuseBadValues()
        {
            using (var ctx = new Context())
            {
                var d = DirectorSettings.Default();
                Assert.Near(d.MaxScreenX, 0.9, 1e-12, "default max screen x");
                Assert.Near(d.FrustumFarClip, 40, 1e-12, "default far clip");
                Assert.Near(d.DronePrediction, 1, 1e-12, "default drone prediction");
                Assert.True(d.PlanFromMotion == 0, "replans start at rest by default (last field)");
                d.PlannerThreads = 2;
                d.Synchronous = 1;
                ctx.DirectorSettings = d;
                Assert.True(ctx.DirectorSettings.PlannerThreads == 2 && ctx.DirectorSettings.Synchronous == 1, "round trip");
                d.PlannerThreads = 99;
                var e = Assert.Throws(Status.InvalidArgument, () => ctx.DirectorSettings = d, "99 threads");
                Assert.True(e.Message.Contains("planner_threads"), "names the field: " + e.Message);
            }
        }

        // Anticipation (docs/director.md): the horizon round-trips, a value outside [0, 10] s
        // is refused by name, and with it on a drone framing walkers plans its goal ahead of
        // where they are, along their velocity.
        [Smoke] public static void AnticipationPlansAheadOfWalkingTargets()
        {
            using (var ctx = new Context())
            {
                var s = SceneSettings.Default();
                s.HasFloor = 1;
                s.FloorZ = 0;
                ctx.LoadScene(Path.Combine(Program.Samples, "scenes/studio.obj"), s);
                var d = ctx.DirectorSettings;
                d.Synchronous = 1;
                d.AnticipationHorizon = 11;
                var e = Assert.Throws(Status.InvalidArgument, () => ctx.DirectorSettings = d, "11 s horizon");
                Assert.True(e.Message.Contains("anticipation_horizon"), "names the field: " + e.Message);
                var start = new DroneState();
                start.Position = new Vec3(7, 1.2, 1.4);
                var drone = ctx.AddDrone(start);
                var walking = new Vec3(0.8, 0, 0);
                var a = ctx.AddTarget(new Vec3(6, 7, 1.6), 0);
                var b = ctx.AddTarget(new Vec3(8, 7, 1.6), 0);
                var goals = new double[2];
                for (int run = 0; run < 2; ++run)
                {
                    d.AnticipationHorizon = run == 0 ? 0 : 3;
                    ctx.DirectorSettings = d;
                    Assert.Near(ctx.DirectorSettings.AnticipationHorizon, d.AnticipationHorizon, 1e-12, "round trip");
                    ctx.SetTargetPose(a, new Vec3(6, 7, 1.6), 0, walking);
                    ctx.SetTargetPose(b, new Vec3(8, 7, 1.6), 0, walking);
                    ctx.RequestFraming(drone, ViewRequest.Of(a, b));
                    ctx.Step(1.0 / 30, new[] { new TrackedDrone(drone, start, 0) });
                    goals[run] = ctx.StepResult(drone).Viewpoint.X;
                }
                // 0.8 m/s over the time to fly about 6 m at 1.2 m/s cruise: well over a metre.
                Assert.True(goals[1] - goals[0] > 1.0, "planned ahead along +x: " + goals[0] + " -> " + goals[1]);
            }
        }

        // docs/director.md, "Roadmap builds off the engine thread": a second Context on a worker
        // thread builds into a cache while the engine's Context keeps stepping; the take-up is a load.
        [Smoke] public static void RoadmapBuildsOnASecondContextWhileTheEngineSteps()
        {
            string cache = Path.Combine(Path.GetTempPath(), "dronecine_cs_off_thread_" + Process.GetCurrentProcess().Id + ".dcrm");
            File.Delete(cache);
            var s = SceneSettings.Default();
            s.HasFloor = 1;
            s.FloorZ = 0;
            string scene = Path.Combine(Program.Samples, "scenes/studio.obj");
            using (var engine = new Context())
            {
                engine.LoadScene(scene, s);
                var start = new DroneState();
                start.Position = new Vec3(7, 1.2, 1.4);
                var drone = engine.AddDrone(start);
                var a = engine.AddTarget(new Vec3(6, 7, 1.6), 0);
                var b = engine.AddTarget(new Vec3(8, 7, 1.6), 0);
                engine.RequestFraming(drone, ViewRequest.Of(a, b));
                var tracked = new[] { new TrackedDrone(drone, start, 0) };
                int engineSteps = 0, seen = -1;
                Exception failed = null;
                var worker = new Thread(() =>
                {
                    try
                    {
                        using (var w = new Context())
                        {
                            w.LoadScene(scene, s);
                            // Held at its first progress call until the engine stepped 10 more times.
                            w.BuildRoadmap(RoadmapSettings.Default(), cache, (fraction, phase) =>
                            {
                                if (seen >= 0) return false;
                                int entered = Volatile.Read(ref engineSteps);
                                var clock = Stopwatch.StartNew();
                                while (Volatile.Read(ref engineSteps) < entered + 10 && clock.Elapsed.TotalSeconds < 20) Thread.Sleep(1);
                                Volatile.Write(ref seen, Volatile.Read(ref engineSteps) - entered);
                                return false;
                            });
                        }
                    }
                    catch (Exception e) { failed = e; }
                });
                worker.Start();
                while (worker.IsAlive)
                {
                    engine.Step(1.0 / 30, tracked);
                    Interlocked.Increment(ref engineSteps);
                    Thread.Sleep(1);
                }
                worker.Join();
                if (failed != null) throw failed;
                Assert.True(seen >= 10, "the engine stepped while the other context built: " + seen);
                engine.BuildRoadmap(RoadmapSettings.Default(), cache);
                Assert.True(engine.RoadmapStats.CacheOutcome == CacheOutcome.Loaded, "the take-up is a cache load");
                Assert.True(engine.RoadmapStats.NodeCount > 0, "a roadmap with nodes");
                engine.Step(1.0 / 30, tracked);
            }
            File.Delete(cache);
        }
    }
}
