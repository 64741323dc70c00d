// P/Invoke for the director and multi-drone coordination areas of dronecine.h: drones,
// targets, view requests, dc_step and its outputs, the framing library and coordination
// statistics. Metres, seconds, radians, world frame Z up. Reuses DroneState, DroneCommand and
// ControllerSettings (Native.Trajectory.cs), PlanStatus (Native.Roadmap.cs), SmoothStatus.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public enum DroneRole : int { Master = 0, Slave = 1 }
    public enum DroneMode : int { Idle = 0, Framing = 1, Sketch = 2 }

    [StructLayout(LayoutKind.Sequential)]
    public struct DroneId
    {
        public int Index;
        public uint Generation;
        // Index is 1-based: 0 is "none" (DC_NULL_ID). Not none does not mean live: Context.IsValid.
        public bool IsNone { get { return Index == 0; } }
        public static DroneId None { get { return default(DroneId); } }
        public bool Equals(DroneId o) { return Index == o.Index && Generation == o.Generation; }
        public override string ToString() { return "drone " + Index + "/" + Generation; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct TargetId
    {
        public int Index;
        public uint Generation;
        // Index is 1-based: 0 is "none" (DC_NULL_ID). Not none does not mean live: Context.IsValid.
        public bool IsNone { get { return Index == 0; } }
        public static TargetId None { get { return default(TargetId); } }
        public bool Equals(TargetId o) { return Index == o.Index && Generation == o.Generation; }
        public override string ToString() { return "target " + Index + "/" + Generation; }
    }

    /// <summary>dc_drone_settings; take it from Default() and change fields.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct DroneSettings
    {
        public int Size;
        public double FovH;            // rad, horizontal camera FOV
        public double Aspect;          // width / height
        public double TiltMin;         // rad, gimbal interval ([0, 0]: fixed camera)
        public double TiltMax;
        public double SafetyDistance;  // m, never closer to a target
        public double Radius;          // m, hull plus tracking error
        public double MaxSpeed;        // m/s along trajectories
        public double MaxAcceleration; // m/s^2
        public DroneRole Role;         // only the first master added stays master
        public ControllerSettings Control; // autopilot model and LQR weights
        public static DroneSettings Default() { return Native.dc_default_drone_settings(); }
    }

    /// <summary>dc_view_request: one or two targets, their screen positions and the DTS view angle.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ViewRequest
    {
        public int Size;
        public int TargetCount;        // 1 or 2
        public TargetId Target0, Target1;
        public Vec2 Screen0, Screen1;  // [-1,1]^2, +y up; default the thirds
        public double Distance;        // m, one target only
        public double Phi;             // DTS view angle, [-1, 1]
        public double Theta;
        public double OcclusionWeight; // w_o in [0, 1]
        public double ViewTolerance;   // DTS units the viewpoint may move for a zero-roll exact shot
        public static ViewRequest Default() { return Native.dc_default_view_request(); }
        /// <summary>The default framing of two targets.</summary>
        public static ViewRequest Of(TargetId a, TargetId b)
        {
            var v = Default();
            v.TargetCount = 2; v.Target0 = a; v.Target1 = b;
            return v;
        }
        /// <summary>The default framing of one target at distance metres.</summary>
        public static ViewRequest Of(TargetId a, double distance)
        {
            var v = Default();
            v.TargetCount = 1; v.Target0 = a; v.Distance = distance;
            return v;
        }
    }

    /// <summary>dc_tracked_drone: a drone's measured state for dc_step.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct TrackedDrone
    {
        public DroneId Id;
        public DroneState State;
        public double GimbalTilt;      // rad, as measured
        public TrackedDrone(DroneId id, DroneState state, double gimbalTilt) { Id = id; State = state; GimbalTilt = gimbalTilt; }
    }

    /// <summary>dc_drone_output: one drone's result of the last dc_step (framed[2] and
    /// framed_screen[2] mirrored as Framed0/Framed1 and FramedScreen0/FramedScreen1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct DroneOutput
    {
        public DroneId Id;
        public DroneMode Mode;
        public DroneRole Role;
        public PlanStatus PlanStatus;     // of the last plan
        public SmoothStatus SmoothStatus; // of the last smoothing
        public int Replanned;             // 1 if a new path was planned in this step
        public int Replans;               // plans since the request
        public DroneCommand Command;      // send this to the drone
        public Vec3 Goal;                 // m, the reference point tracked now
        public Vec3 GoalVelocity;         // m/s
        public double GoalYaw;            // rad
        public double GoalTilt;           // rad
        public Vec3 Viewpoint;            // m, end of the path
        public double Progress;           // fraction of the path's arc length done
        public double OrientationResidual;
        public double PlanningMs;
        public double SmoothingMs;
        public int Framing;               // slaves: library framing index, -1 none
        public int HardConflicts;
        public int SoftConflicts;
        public int FramedCount;           // targets framed now (0: none)
        public TargetId Framed0, Framed1;
        public Vec2 FramedScreen0, FramedScreen1;
        // Safety: m from the drone's centre to the nearest surface of each HazardKind
        // (clearance[6] in the header); +inf when there is none of that kind.
        public double ClearanceStatic, ClearanceObstacles, ClearanceDrones, ClearanceBounds, ClearanceRegions, ClearanceTargets;
        public SafetyFlags SafetyFlags;   // what the safety layer did this step
        public int ThreatKind;            // HazardKind predicted at the goal or drone, -1 none
        public double ThreatTime;         // s until it is predicted within radius + margin + 0.25 m
        public int PlanPending;           // 1 while a plan runs on a worker (the drone keeps its curve or holds; safety stays on)
        /// <summary>The smallest clearance over every hazard kind (m, centre to surface).</summary>
        public double MinClearance
        {
            get
            {
                return Math.Min(Math.Min(Math.Min(ClearanceStatic, ClearanceObstacles), Math.Min(ClearanceDrones, ClearanceBounds)),
                                Math.Min(ClearanceRegions, ClearanceTargets));
            }
        }
        public int FramingFeasible;        // 1 realisable within 0.02, 0 not, -1 not framing
        public double FramingBestResidual; // best mean screen error found (normalised units)
        public Vec3 AskedViewpoint;        // m: the DTS point of the asked view angle
        public double ViewpointSpeed;      // m/s the targets move the viewpoint; above max speed the drone lags
    }

    /// <summary>dc_framing_info: one framing of the loaded library.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FramingInfo
    {
        public int Size;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 64)] public byte[] NameUtf8; // NUL-terminated
        public int TargetCount;           // 1 or 2
        public int Subject;               // one-target framings: 0 = A, 1 = B
        public double AlphaMin, AlphaMax; // rad (two targets) or m (one target: distance)
        public double PhiMin, PhiMax;
        public double ThetaMin, ThetaMax;

        public string Name
        {
            get
            {
                if (NameUtf8 == null) return "";
                int n = Array.IndexOf(NameUtf8, (byte)0);
                if (n < 0) n = NameUtf8.Length;
                return System.Text.Encoding.UTF8.GetString(NameUtf8, 0, n);
            }
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct CoordinationStats
    {
        public int Size;
        public int Active;           // 1 if the last step coordinated slaves
        public int Assignments;      // full min-conflict runs so far
        public int Repairs;          // local repairs that reassigned someone
        public int LastReassigned;   // drones reassigned in the last step
        public int HardConflicts;    // in the current assignment
        public int SoftConflicts;
        public double LastMs;        // coordination time in the last step
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern DroneSettings dc_default_drone_settings();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_add(ContextHandle ctx, ref DroneSettings s, ref DroneState initial, out DroneId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_remove(ContextHandle ctx, DroneId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_target_add(ContextHandle ctx, Vec3 position, double yaw, out TargetId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_target_remove(ContextHandle ctx, TargetId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_target_set_pose(ContextHandle ctx, TargetId id, Vec3 position, double yaw, Vec3 velocity);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern int dc_drone_is_valid(ContextHandle ctx, DroneId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern int dc_target_is_valid(ContextHandle ctx, TargetId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern ViewRequest dc_default_view_request();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_request_framing(ContextHandle ctx, DroneId drone, ref ViewRequest view);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_request_sketch(ContextHandle ctx, DroneId drone, [In] Vec3[] points, int count, ref ViewRequest framed);
        // The same entry point with framed = NULL (the camera looks ahead).
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl, EntryPoint = "dc_drone_request_sketch")]
        internal static extern Status dc_drone_request_sketch_unframed(ContextHandle ctx, DroneId drone, [In] Vec3[] points, int count, IntPtr framed);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_request_hold(ContextHandle ctx, DroneId drone);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_set_speed_input(ContextHandle ctx, DroneId drone, double speed);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_step(ContextHandle ctx, double dt, [In] TrackedDrone[] tracked, int count);
        // *out: library-owned dc_drone_output array, valid until the next dc_step/add/remove. Never freed here.
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_step_results(ContextHandle ctx, out IntPtr outputs, out int count);
        // *points: library-owned dc_vec3 array, valid until the next mutating call. Never freed here.
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_get_path(ContextHandle ctx, DroneId drone, out IntPtr points, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_sample_trajectory(ContextHandle ctx, DroneId drone, int count, [Out] Vec3[] positions, out int written);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_drone_make_master(ContextHandle ctx, DroneId drone);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_framing_library_load(ContextHandle ctx, byte[] pathUtf8);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_framing_library_count(ContextHandle ctx, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_framing_library_get(ContextHandle ctx, int index, ref FramingInfo info);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_coordination_get_stats(ContextHandle ctx, ref CoordinationStats stats);

        // Copies count structs from a library-owned array; the library keeps ownership.
        internal static T[] CopyOut<T>(IntPtr p, int count) where T : struct
        {
            if (p == IntPtr.Zero || count <= 0) return new T[0];
            int stride = Marshal.SizeOf(typeof(T));
            var a = new T[count];
            for (int i = 0; i < count; ++i)
                a[i] = (T)Marshal.PtrToStructure(new IntPtr(p.ToInt64() + (long)i * stride), typeof(T));
            return a;
        }
    }
}
