// Drones, targets, requests, dc_step and its outputs; the framing library and multi-drone
// coordination. Everything the library hands out by pointer is copied before returning.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public sealed partial class Context
    {
        static void RequireDrone(DroneId id, string name)
        {
            if (id.IsNone) throw new ArgumentException(name + " is the none drone id", name);
        }

        static void RequireTarget(TargetId id, string name)
        {
            if (id.IsNone) throw new ArgumentException(name + " is the none target id", name);
        }

        // Only the targets the request uses (TargetCount 1 or 2); other counts are the library's to refuse.
        // The names are built only when throwing: a request per frame must not make garbage.
        static void RequireViewTargets(ViewRequest v, string name)
        {
            if (v.TargetCount >= 1 && v.Target0.IsNone) RequireTarget(v.Target0, name + ".Target0");
            if (v.TargetCount == 2 && v.Target1.IsNone) RequireTarget(v.Target1, name + ".Target1");
        }

        public DroneId AddDrone(DroneSettings settings, DroneState initial)
        {
            DroneId id;
            Check(Native.dc_drone_add(Handle, ref settings, ref initial, out id));
            return id;
        }

        public DroneId AddDrone(DroneState initial) { return AddDrone(DroneSettings.Default(), initial); }

        public void RemoveDrone(DroneId id)
        {
            RequireDrone(id, "id");
            Check(Native.dc_drone_remove(Handle, id));
        }

        /// <summary>position: the framed point (head), m; yaw: facing, rad (0 faces +Y).</summary>
        public TargetId AddTarget(Vec3 position, double yaw)
        {
            TargetId id;
            Check(Native.dc_target_add(Handle, position, yaw, out id));
            return id;
        }

        public void RemoveTarget(TargetId id)
        {
            RequireTarget(id, "id");
            Check(Native.dc_target_remove(Handle, id));
        }

        /// <summary>The actor's pose this frame; velocity: m/s, used to anticipate (may be zero).</summary>
        public void SetTargetPose(TargetId id, Vec3 position, double yaw, Vec3 velocity)
        {
            RequireTarget(id, "id");
            Check(Native.dc_target_set_pose(Handle, id, position, yaw, velocity));
        }

        public void SetTargetPose(TargetId id, Vec3 position, double yaw) { SetTargetPose(id, position, yaw, new Vec3(0, 0, 0)); }

        /// <summary>True if id names a live drone of this context (false for none, stale or foreign ids).</summary>
        public bool IsValid(DroneId id) { return Native.dc_drone_is_valid(Handle, id) != 0; }
        /// <summary>True if id names a live target of this context.</summary>
        public bool IsValid(TargetId id) { return Native.dc_target_is_valid(Handle, id) != 0; }

        public void RequestFraming(DroneId drone, ViewRequest view)
        {
            RequireDrone(drone, "drone");
            RequireViewTargets(view, "view");
            Check(Native.dc_drone_request_framing(Handle, drone, ref view));
        }

        /// <summary>points: the 3D sketch (m, heights included), at least 2; framed: targets kept
        /// framed along the way, or null (the camera looks ahead).</summary>
        public void RequestSketch(DroneId drone, Vec3[] points, ViewRequest? framed)
        {
            RequireDrone(drone, "drone");
            if (points == null) throw new ArgumentNullException("points");
            if (framed.HasValue)
            {
                var v = framed.Value;
                RequireViewTargets(v, "framed");
                Check(Native.dc_drone_request_sketch(Handle, drone, points, points.Length, ref v));
            }
            else
            {
                Check(Native.dc_drone_request_sketch_unframed(Handle, drone, points, points.Length, IntPtr.Zero));
            }
        }

        public void RequestHold(DroneId drone)
        {
            RequireDrone(drone, "drone");
            Check(Native.dc_drone_request_hold(Handle, drone));
        }

        /// <summary>m/s along a sketched path, clamped by the library to [0, max_speed].</summary>
        public void SetSpeedInput(DroneId drone, double speed)
        {
            RequireDrone(drone, "drone");
            Check(Native.dc_drone_set_speed_input(Handle, drone, speed));
        }

        /// <summary>Advances the director by dt seconds (0 &lt; dt &lt;= 1, checked by the library)
        /// with the tracked drones (null or empty: all keep their last state). Allocates nothing.</summary>
        public void Step(double dt, TrackedDrone[] tracked)
        {
            Step(dt, tracked, tracked == null ? 0 : tracked.Length);
        }

        /// <summary>Step with the first count entries of tracked, so a caller can keep one
        /// preallocated array for a changing number of drones. Allocates nothing unless it throws.</summary>
        public void Step(double dt, TrackedDrone[] tracked, int count)
        {
            int capacity = tracked == null ? 0 : tracked.Length;
            if (count < 0 || count > capacity) ThrowCount(count, capacity);
            for (int i = 0; i < count; ++i)
                if (tracked[i].Id.IsNone) ThrowNoneTracked(i);
            Check(Native.dc_step(Handle, dt, tracked, count));
        }

        // The error paths build their sentences here, so the success path never touches a string.
        static void ThrowCount(int count, int capacity)
        {
            throw new ArgumentOutOfRangeException("count", "count must be in [0, " + capacity + "] (tracked.Length), got " + count);
        }

        static void ThrowNoneTracked(int i)
        {
            throw new ArgumentException("tracked[" + i + "].Id is the none drone id", "tracked");
        }

        /// <summary>The outputs of the last Step, one per drone, in a new array (it survives the
        /// next Step). Allocates; a per-frame caller uses StepResults(DroneOutput[]).</summary>
        public DroneOutput[] StepResults()
        {
            var all = new DroneOutput[StepResultCount];
            StepResults(all);
            return all;
        }

        /// <summary>Number of outputs the last Step produced (one per drone).</summary>
        public int StepResultCount
        {
            get { IntPtr p; int n; Check(Native.dc_step_results(Handle, out p, out n)); return n; }
        }

        /// <summary>Copies the last Step's outputs into buffer and returns how many there are.
        /// Allocates nothing in steady state; ArgumentException if buffer is null or shorter than
        /// StepResultCount (nothing is copied then).</summary>
        public int StepResults(DroneOutput[] buffer)
        {
            if (buffer == null) throw new ArgumentNullException("buffer");
            IntPtr p;
            int n;
            Check(Native.dc_step_results(Handle, out p, out n));
            if (n > buffer.Length) ThrowShort(buffer.Length, n);
            outputCopy.CopyOut(p, buffer, n);
            return n;
        }

        static void ThrowShort(int length, int count)
        {
            throw new ArgumentException("buffer holds " + length + " outputs but the last step has " + count +
                                        " (size it from StepResultCount)", "buffer");
        }

        // Reused by StepResults(buffer): a native-to-managed copy that allocates only when it grows.
        readonly BlittableCopy<DroneOutput> outputCopy = new BlittableCopy<DroneOutput>();
        readonly DroneOutput[] oneOutput = new DroneOutput[1];

        /// <summary>The last Step's output of one drone into output; false if the drone has
        /// none (added after the step, or removed). Allocates nothing.</summary>
        public bool TryGetStepResult(DroneId drone, out DroneOutput output)
        {
            RequireDrone(drone, "drone");
            IntPtr p;
            int n;
            Check(Native.dc_step_results(Handle, out p, out n));
            int at = outputCopy.Find(p, n, drone.Index, drone.Generation);
            if (at < 0)
            {
                output = default(DroneOutput);
                return false;
            }
            outputCopy.CopyOut(outputCopy.Element(p, at), oneOutput, 1);
            output = oneOutput[0];
            return true;
        }

        /// <summary>The last Step's output of one drone; UnknownId if the drone has none.</summary>
        public DroneOutput StepResult(DroneId drone)
        {
            DroneOutput o;
            if (TryGetStepResult(drone, out o)) return o;
            throw new DroneCineException(Status.UnknownId,
                "the last step has no output for " + drone + " (added after the step, or removed)");
        }

        /// <summary>The drone's planned polyline (portal centres, m), copied.</summary>
        public Vec3[] GetPath(DroneId drone)
        {
            RequireDrone(drone, "drone");
            IntPtr p;
            int n;
            Check(Native.dc_drone_get_path(Handle, drone, out p, out n));
            return Native.CopyOut<Vec3>(p, n);
        }

        /// <summary>count &gt;= 2 positions along the drone's smoothed trajectory, uniform in time;
        /// empty when it has none.</summary>
        public Vec3[] SampleTrajectory(DroneId drone, int count)
        {
            RequireDrone(drone, "drone");
            if (count < 2) throw new ArgumentOutOfRangeException("count", "count must be >= 2, got " + count);
            var points = new Vec3[count];
            int written;
            Check(Native.dc_drone_sample_trajectory(Handle, drone, count, points, out written));
            if (written == count) return points;
            var some = new Vec3[Math.Max(0, Math.Min(written, count))];
            Array.Copy(points, some, some.Length);
            return some;
        }

        /// <summary>Makes drone the master; the previous master becomes a slave.</summary>
        public void MakeMaster(DroneId drone)
        {
            RequireDrone(drone, "drone");
            Check(Native.dc_drone_make_master(Handle, drone));
        }

        /// <summary>Loads a framing library (JSON, see samples/framings.json); the previous one
        /// stays if the file is invalid.</summary>
        public void LoadFramingLibrary(string path)
        {
            if (path == null) throw new ArgumentNullException("path");
            Check(Native.dc_framing_library_load(Handle, Native.Utf8(path)));
        }

        public int FramingCount
        {
            get { int n; Check(Native.dc_framing_library_count(Handle, out n)); return n; }
        }

        public FramingInfo GetFraming(int index)
        {
            var info = new FramingInfo();
            info.Size = Marshal.SizeOf(typeof(FramingInfo));
            info.NameUtf8 = new byte[64];
            Check(Native.dc_framing_library_get(Handle, index, ref info));
            return info;
        }

        public CoordinationStats CoordinationStats
        {
            get
            {
                var s = new CoordinationStats();
                s.Size = Marshal.SizeOf(typeof(CoordinationStats));
                Check(Native.dc_coordination_get_stats(Handle, ref s));
                return s;
            }
        }
    }
}
