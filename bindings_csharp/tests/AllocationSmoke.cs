// The per-frame calls of an engine allocate no managed memory once warmed up: a game
// collecting garbage every few frames hitches. Measured with mono's
// GC.GetAllocatedBytesForCurrentThread (exact bytes allocated by this thread).
using System;
using System.IO;

namespace DroneCine.Smoke
{
    public static class AllocationSmoke
    {
        const double Dt = 1.0 / 30;
        static int replanned;  // drone-steps that planned a new path

        static DroneState At(double x, double y, double z)
        {
            var st = new DroneState();
            st.Position = new Vec3(x, y, z);
            return st;
        }

        // The frame an engine runs: actors move, the drones report their state, dc_step, read back.
        static void Frame(Context ctx, int k, TargetId a, TargetId b, TrackedDrone[] tracked, DroneOutput[] outs)
        {
            double s = 0.3 * Math.Sin(k * 0.05);
            ctx.SetTargetPose(a, new Vec3(6 + s, 7, 1.6), 0, new Vec3(0.015 * Math.Cos(k * 0.05) * 30, 0, 0));
            ctx.SetTargetPose(b, new Vec3(8 + s, 7, 1.6), 0);
            ctx.Step(Dt, tracked, tracked.Length);
            int n = ctx.StepResults(outs);
            for (int i = 0; i < tracked.Length; ++i)
            {
                DroneOutput o;
                if (!ctx.TryGetStepResult(tracked[i].Id, out o)) throw new Exception("no output for a tracked drone");
                if (o.Replanned != 0) ++replanned;
                // Kinematic drone: jump a step towards the goal.
                var p = tracked[i].State.Position;
                tracked[i].State.Position = new Vec3(p.X + (o.Goal.X - p.X) * 0.2, p.Y + (o.Goal.Y - p.Y) * 0.2, p.Z + (o.Goal.Z - p.Z) * 0.2);
                tracked[i].State.Yaw = o.GoalYaw;
                tracked[i].GimbalTilt = o.GoalTilt;
            }
            if (n != tracked.Length) throw new Exception("one output per drone");
        }

        [Smoke] public static void StepAndResultsAllocateNothingOver1000Steps()
        {
            using (var ctx = new Context())
            {
                var st = SceneSettings.Default();
                st.HasFloor = 1;
                ctx.LoadScene(Path.Combine(Program.Samples, "scenes/studio.obj"), st);
                var master = ctx.AddDrone(DroneSettings.Default(), At(7, 1.2, 1.4));
                var slave = ctx.AddDrone(DroneSettings.Default(), At(3, 2, 1.6));
                var a = ctx.AddTarget(new Vec3(6, 7, 1.6), 0);
                var b = ctx.AddTarget(new Vec3(8, 7, 1.6), 0);
                ctx.RequestFraming(master, ViewRequest.Of(a, b));
                var tracked = new[] { new TrackedDrone(master, At(7, 1.2, 1.4), 0), new TrackedDrone(slave, At(3, 2, 1.6), 0) };
                var outs = new DroneOutput[4];
                for (int k = 0; k < 100; ++k) Frame(ctx, k, a, b, tracked, outs);  // JIT, buffers grown
                replanned = 0;
                long before = GC.GetAllocatedBytesForCurrentThread();
                for (int k = 100; k < 1100; ++k)
                {
                    // The shot asked again mid-way: the plan it causes must not allocate either.
                    if (k == 500) ctx.RequestFraming(master, ViewRequest.Of(a, b));
                    Frame(ctx, k, a, b, tracked, outs);
                }
                long bytes = GC.GetAllocatedBytesForCurrentThread() - before;
                Assert.True(bytes == 0, "1000 frames allocated " + bytes + " managed bytes");
                Assert.True(replanned > 0, "the measured frames include a replan");
                // The counter does see the allocating convenience, so the zero above is a measurement.
                long probe = GC.GetAllocatedBytesForCurrentThread();
                ctx.StepResults();
                Assert.True(GC.GetAllocatedBytesForCurrentThread() - probe > 0, "StepResults() allocates and is counted");
                Assert.True(outs[0].Id.Equals(master) && outs[1].Id.Equals(slave), "outputs copied in drone order");
                Assert.True(outs[0].Mode == DroneMode.Framing, "the master frames the actors");
            }
        }

        [Smoke] public static void ShortBufferIsAClearError()
        {
            using (var ctx = new Context())
            {
                var d0 = ctx.AddDrone(At(1, 1, 1));
                ctx.AddDrone(At(3, 1, 1));
                ctx.Step(Dt, null);
                Assert.True(ctx.StepResultCount == 2, "two outputs");
                try
                {
                    ctx.StepResults(new DroneOutput[1]);
                    throw new Exception("a one-element buffer was accepted for two outputs");
                }
                catch (ArgumentException e) { Assert.True(e.Message.Contains("holds 1") && e.Message.Contains("has 2"), e.Message); }
                var buf = new DroneOutput[2];
                Assert.True(ctx.StepResults(buf) == 2 && buf[0].Id.Equals(d0), "a big enough buffer is filled");
                var removed = ctx.AddDrone(At(5, 1, 1));
                DroneOutput o;
                Assert.True(!ctx.TryGetStepResult(removed, out o), "a drone added after the step has no output");
                Assert.Throws(Status.UnknownId, () => ctx.StepResult(removed), "StepResult names the missing output");
                try
                {
                    ctx.Step(Dt, new[] { new TrackedDrone() }, 1);
                    throw new Exception("a none id was accepted");
                }
                catch (ArgumentException e) { Assert.True(e.Message.Contains("tracked[0]"), e.Message); }
            }
        }
    }
}

namespace DroneCine.Smoke
{
    // The DroneCineDirector sample's logic (Samples~), run here without Unity.
    public static class DirectorRigSmoke
    {
        [Smoke] public static void RigFramesTwoActorsInUnitysFrame()
        {
            // The studio's OBJ is in dronecine's frame; the rig takes Unity values for everything else.
            using (var rig = new DroneCine.Samples.DirectorRig(Path.Combine(Program.Samples, "scenes/studio.obj"), UpAxis.Z, false))
            {
                // Unity (x, y, z) = dronecine (x, z, y): actors 7 m ahead at head height.
                int a = rig.AddActor(new UnityVector3(6, 1.6f, 7), 0);
                int b = rig.AddActor(new UnityVector3(8, 1.6f, 7), 0);
                int d = rig.AddDrone(new UnityVector3(7, 1.4f, 1.2f), 0);
                rig.FrameActors(d, a, b);
                for (int k = 0; k < 300; ++k)
                {
                    rig.Step(1.0 / 30);
                    rig.FollowGoals();
                }
                var o = rig.Output(d);
                Assert.True(o.Mode == DroneMode.Framing && o.Replans >= 1, "the rig's drone frames the actors");
                Assert.True(o.FramedCount == 2, "both actors framed, got " + o.FramedCount);
                var p = rig.Position(d);
                var vp = UnityFrame.ToUnity(o.Viewpoint);
                double miss = Math.Sqrt((p.x - vp.x) * (p.x - vp.x) + (p.y - vp.y) * (p.y - vp.y) + (p.z - vp.z) * (p.z - vp.z));
                Assert.True(miss < 0.5, "drone at its viewpoint in Unity coordinates, off by " + miss);
                // The Unity camera rotation looks at the actors: they are ahead of it, not behind.
                double yaw, tilt, roll;
                UnityFrame.ToDronecine(rig.CameraRotation(d), out yaw, out tilt, out roll);
                var mid = UnityFrame.ToDronecine(new UnityVector3(7, 1.6f, 7));
                var at = UnityFrame.ToDronecine(p);
                double ahead = -Math.Sin(yaw) * (mid.X - at.X) + Math.Cos(yaw) * (mid.Y - at.Y);
                Assert.True(ahead > 0, "the actors are in front of the Unity camera");
            }
        }
    }
}
