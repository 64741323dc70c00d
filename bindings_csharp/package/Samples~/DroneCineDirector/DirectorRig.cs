// All of the DroneCineDirector sample's logic, in plain C# so mono's tests run it: a context
// over a scene in Unity's frame, actors and drones given as Unity values, one framing per
// drone, and a per-frame Step that allocates nothing.
using System;
using System.Collections.Generic;

namespace DroneCine.Samples
{
    public sealed class DirectorRig : IDisposable
    {
        readonly Context ctx = new Context();
        readonly List<TargetId> actors = new List<TargetId>();
        TrackedDrone[] tracked = new TrackedDrone[0];
        DroneOutput[] outputs = new DroneOutput[0];

        /// <summary>scenePath: a mesh in Unity's frame (left-handed, y up, metres) unless up says otherwise.
        /// roadmap: false flies without a roadmap (straight lines; fine for open scenes).</summary>
        public DirectorRig(string scenePath, UpAxis up, bool roadmap)
        {
            var s = SceneSettings.Default();
            s.UpAxis = up;
            try
            {
                ctx.LoadScene(scenePath, s);
                if (roadmap) ctx.BuildRoadmap(RoadmapSettings.Default());
            }
            catch
            {
                ctx.Dispose();
                throw;
            }
        }

        public Context Context { get { return ctx; } }
        public int DroneCount { get { return tracked.Length; } }

        public int AddActor(UnityVector3 head, double unityYawDeg)
        {
            actors.Add(ctx.AddTarget(UnityFrame.ToDronecine(head), UnityFrame.YawToDronecine(unityYawDeg)));
            return actors.Count - 1;
        }

        public int AddDrone(UnityVector3 position, double unityYawDeg)
        {
            var st = new DroneState();
            st.Position = UnityFrame.ToDronecine(position);
            st.Yaw = UnityFrame.YawToDronecine(unityYawDeg);
            var id = ctx.AddDrone(st);
            Array.Resize(ref tracked, tracked.Length + 1);
            tracked[tracked.Length - 1] = new TrackedDrone(id, st, 0);
            outputs = new DroneOutput[tracked.Length];
            return tracked.Length - 1;
        }

        /// <summary>Two actors on the thirds (the library's default two-target framing).</summary>
        public void FrameActors(int drone, int actorA, int actorB)
        {
            ctx.RequestFraming(tracked[drone].Id, ViewRequest.Of(actors[actorA], actors[actorB]));
        }

        public void SetActor(int actor, UnityVector3 head, double unityYawDeg, UnityVector3 velocity)
        {
            ctx.SetTargetPose(actors[actor], UnityFrame.ToDronecine(head), UnityFrame.YawToDronecine(unityYawDeg),
                              UnityFrame.ToDronecine(velocity));
        }

        /// <summary>A real (or physics-simulated) drone's measured state; call before Step.</summary>
        public void SetMeasured(int drone, UnityVector3 position, UnityVector3 velocity, double unityYawDeg, double gimbalTilt)
        {
            tracked[drone].State.Position = UnityFrame.ToDronecine(position);
            tracked[drone].State.Velocity = UnityFrame.ToDronecine(velocity);
            tracked[drone].State.Yaw = UnityFrame.YawToDronecine(unityYawDeg);
            tracked[drone].GimbalTilt = gimbalTilt;
        }

        /// <summary>One engine frame. Allocates nothing.</summary>
        public void Step(double dt)
        {
            ctx.Step(dt, tracked, tracked.Length);
            ctx.StepResults(outputs);
        }

        /// <summary>Without a drone to measure, moves each drone onto its goal (a camera rig that
        /// follows the plan exactly). Allocates nothing.</summary>
        public void FollowGoals()
        {
            for (int i = 0; i < tracked.Length; ++i)
            {
                tracked[i].State.Velocity = outputs[i].GoalVelocity;
                tracked[i].State.Position = outputs[i].Goal;
                tracked[i].State.Yaw = outputs[i].GoalYaw;
                tracked[i].GimbalTilt = outputs[i].GoalTilt;
            }
        }

        public DroneOutput Output(int drone) { return outputs[drone]; }
        public UnityVector3 Position(int drone) { return UnityFrame.ToUnity(tracked[drone].State.Position); }
        /// <summary>The camera's rotation in Unity: the drone's yaw and gimbal tilt.</summary>
        public UnityQuaternion CameraRotation(int drone)
        {
            return UnityFrame.ToUnity(tracked[drone].State.Yaw, tracked[drone].GimbalTilt, 0);
        }

        public void Dispose() { ctx.Dispose(); }
    }
}
