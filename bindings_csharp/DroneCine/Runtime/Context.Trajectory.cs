// Trajectory smoothing, evaluation, time-free following and the LQR controller.
using System;

namespace DroneCine
{
    public sealed partial class Context
    {
        /// <summary>Smooths key points (portals: null, or one per key point, e.g. a plan's; the ends are ignored).</summary>
        public TrajectoryId SmoothTrajectory(Vec3[] keyPoints, Portal[] portals, TrajectorySettings settings)
        {
            if (keyPoints == null) throw new ArgumentNullException("keyPoints");
            if (portals != null && portals.Length != keyPoints.Length)
                throw new ArgumentException("portals must be null or one per key point", "portals");
            TrajectoryId id;
            Check(Native.dc_trajectory_smooth(Handle, keyPoints, portals, keyPoints.Length, ref settings, out id));
            return id;
        }

        public TrajectoryId SmoothTrajectory(Vec3[] keyPoints, Portal[] portals)
        {
            return SmoothTrajectory(keyPoints, portals, TrajectorySettings.Default());
        }

        public void DestroyTrajectory(TrajectoryId id) { Check(Native.dc_trajectory_destroy(Handle, id)); }
        public bool IsValid(TrajectoryId id) { return Native.dc_trajectory_is_valid(Handle, id) != 0; }

        public TrajectoryInfo TrajectoryInfo(TrajectoryId id)
        {
            var info = new TrajectoryInfo();
            info.Size = System.Runtime.InteropServices.Marshal.SizeOf(typeof(TrajectoryInfo));
            Check(Native.dc_trajectory_get_info(Handle, id, ref info));
            return info;
        }

        public TrajectorySample Evaluate(TrajectoryId id, double t)
        {
            TrajectorySample s;
            Check(Native.dc_trajectory_evaluate(Handle, id, t, out s));
            return s;
        }

        public TrajectorySample[] SampleTrajectory(TrajectoryId id, int count)
        {
            if (count < 2) throw new ArgumentOutOfRangeException("count", "count must be >= 2");
            var samples = new TrajectorySample[count];
            Check(Native.dc_trajectory_sample_uniform(Handle, id, count, samples));
            return samples;
        }

        public Vec3[] TrajectoryKeyPoints(TrajectoryId id, out double[] times)
        {
            int n = TrajectoryInfo(id).SegmentCount + 1;
            var points = new Vec3[n];
            times = new double[n];
            Check(Native.dc_trajectory_get_key_points(Handle, id, points, times, n, out n));
            return points;
        }

        public FollowerId CreateFollower(TrajectoryId trajectory, FollowerSettings settings)
        {
            FollowerId id;
            Check(Native.dc_follower_create(Handle, trajectory, ref settings, out id));
            return id;
        }

        public FollowGoal FollowStep(FollowerId id, double dt, Vec3 dronePosition, double input, FollowInput mode)
        {
            FollowGoal g;
            Check(Native.dc_follower_step(Handle, id, dt, dronePosition, input, (int)mode, out g));
            return g;
        }

        public void DestroyFollower(FollowerId id) { Check(Native.dc_follower_destroy(Handle, id)); }
        public bool IsValid(FollowerId id) { return Native.dc_follower_is_valid(Handle, id) != 0; }

        /// <summary>One LQR command for the drone's state and where it should be now.</summary>
        public DroneCommand ControllerStep(ControllerSettings settings, DroneState state, Reference reference)
        {
            DroneCommand c;
            Check(Native.dc_controller_step(Handle, ref settings, ref state, ref reference, out c));
            return c;
        }
    }
}
