using System;
using System.IO;

namespace DroneCine.Smoke
{
    public static class RoadmapSmoke
    {
        // The studio with its floor; other smoke tests use it too.
        internal static Context Studio()
        {
            var ctx = new Context();
            var s = SceneSettings.Default();
            s.HasFloor = 1;
            s.FloorZ = 0;
            ctx.LoadScene(Path.Combine(Program.Samples, "scenes/studio.obj"), s);
            return ctx;
        }

        static RoadmapSettings Quick()
        {
            var r = RoadmapSettings.Default();
            r.VisibilityRays = 2;
            return r;
        }

        [Smoke] public static void BuildsWithProgressAndCancels()
        {
            using (var ctx = Studio())
            {
                int calls = 0;
                ctx.BuildRoadmap(Quick(), null, (f, phase) => { ++calls; return false; });
                Assert.True(calls > 1, "progress called");
                var st = ctx.RoadmapStats;
                Assert.True(st.SphereCount > 10 && st.NodeCount > 10, "roadmap counts");
                var settings = Quick();
                settings.Seed = 9;
                Assert.Throws(Status.Cancelled, () => ctx.BuildRoadmap(settings, null, (f, phase) => phase == "graph"), "cancel");
                Assert.True(ctx.RoadmapStats.NodeCount == st.NodeCount, "previous roadmap kept");
                Assert.True(ctx.RoadmapNodes().Length == st.NodeCount, "nodes copied");
                Assert.True(ctx.RoadmapSpheres().Length == st.SphereCount, "spheres copied");
                Assert.True(ctx.RoadmapEdges().Length == st.EdgeCount, "edges copied");
                Assert.Near(ctx.SphereVisibility(0, 0), 1.0, 0, "self visibility");
            }
        }

        sealed class CallbackFailed : Exception { public CallbackFailed() : base("the user's progress callback failed") { } }

        [Smoke] public static void ProgressExceptionReachesTheCaller()
        {
            using (var ctx = Studio())
            {
                ctx.BuildRoadmap(Quick());
                var before = ctx.RoadmapStats;
                var settings = Quick();
                settings.Seed = 5;
                int callsAfterThrow = 0;
                bool thrown = false;
                try
                {
                    ctx.BuildRoadmap(settings, null, (f, phase) =>
                    {
                        if (thrown) ++callsAfterThrow;
                        if (f > 0.2) { thrown = true; throw new CallbackFailed(); }
                        return false;
                    });
                    throw new Exception("BuildRoadmap returned although its progress callback threw");
                }
                catch (CallbackFailed e)
                {
                    Assert.True(e.StackTrace != null && e.StackTrace.Contains("ProgressExceptionReachesTheCaller"), "the callback's own stack trace");
                }
                Assert.True(callsAfterThrow == 0, "no progress calls after the throw, got " + callsAfterThrow);
                Assert.True(ctx.RoadmapStats.NodeCount == before.NodeCount, "previous roadmap kept");
                // The cancel the wrapper used to stop the build is not left behind as a stale error.
                var next = Assert.Throws(Status.InvalidArgument, () => ctx.SphereVisibility(-1, 0), "next error is its own");
                Assert.True(!next.Message.ToLowerInvariant().Contains("cancel"), "stale sentence: " + next.Message);
            }
        }

        [Smoke] public static void CacheRoundTrip()
        {
            using (var ctx = Studio())
            {
                string path = Path.Combine(Path.GetTempPath(), "dc_smoke_" + System.Diagnostics.Process.GetCurrentProcess().Id + ".dcrm");
                if (File.Exists(path)) File.Delete(path);
                ctx.BuildRoadmap(Quick(), path);
                Assert.True(ctx.RoadmapStats.CacheOutcome == CacheOutcome.BuiltAndSaved, "saved");
                ctx.BuildRoadmap(Quick(), path);
                Assert.True(ctx.RoadmapStats.CacheOutcome == CacheOutcome.Loaded, "loaded: " + ctx.RoadmapCacheMessage);
                File.Delete(path);
            }
        }

        [Smoke] public static void PlansFramingAndSketchPaths()
        {
            using (var ctx = Studio())
            {
                ctx.BuildRoadmap(Quick());
                var spheres = ctx.RoadmapSpheres();
                Sphere a = spheres[0], b = spheres[spheres.Length - 1];
                var req = FramingPlanRequest.Default();
                req.Start = a.Centre;
                req.Goal = b.Centre;
                req.TargetA = new Vec3(6, 5, 1.6);
                req.TargetB = new Vec3(8, 6, 1.6);
                var path = ctx.PlanFraming(req);
                Assert.True(path.Status == PlanStatus.Exact, "framing: " + Context.PlanStatusName(path.Status));
                Assert.True(path.Points.Length >= 2 && path.Nodes[0] == -1, "polyline with start");
                int bad;
                Assert.True(ctx.CheckPath(PathKind.Framing, out bad) && bad == -1, "still valid");
                var sketch = new[] { a.Centre, b.Centre };
                var sp = ctx.PlanSketch(sketch, SketchPlanRequest.Default());
                Assert.True(sp.Found, "sketch: " + Context.PlanStatusName(sp.Status));
                Assert.True(sp.SketchIndex != null && sp.SketchIndex.Length == sp.Points.Length, "sketch indices");
                req.OcclusionWeight = 3;
                Assert.Throws(Status.InvalidArgument, () => ctx.PlanFraming(req), "w_o out of range");
            }
        }

        [Smoke] public static void RegionsBlockNodes()
        {
            using (var ctx = Studio())
            {
                ctx.BuildRoadmap(Quick());
                ctx.SetRoadmapRegions(new[] { new[] { new Plane(new Vec3(1, 0, 0), 3) } });
                Assert.True(ctx.RoadmapStats.BlockedNodes > 0, "blocked by region");
                ctx.SetRoadmapRegions(null);
                Assert.True(ctx.RoadmapStats.BlockedNodes == 0, "cleared");
            }
        }
    }
}
