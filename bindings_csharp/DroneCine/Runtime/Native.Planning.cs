// P/Invoke for the director's planning settings (synchronous or on worker threads, the
// director's tuning numbers) and planning counters: dc_director_settings, dc_planning_stats.
using System.Runtime.InteropServices;

namespace DroneCine
{
    /// <summary>dc_director_settings: how and when the director plans. Start from Default().</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct DirectorSettings
    {
        public int Size;
        public int Synchronous;              // 1: plan inside Step (deterministic); default 0
        public int PlannerThreads;           // worker threads, 1..16; default 1
        public double ReplanDistance;        // m the framing goal moves before a replan; default 0.75
        public double MinReplanInterval;     // s between replans of one drone; default 0.5
        public double FramingSpeedFraction;  // (0,1] of max speed in framing mode; default 0.6
        public double EndCapture;            // m from the path's end: track the live viewpoint; default 0.3
        public double ExclusionTime;         // s an unreachable slave framing is skipped; default 3
        public double DroneClearance;        // m between drones beyond their radii; default 0.5
        public double FallbackGrace;         // s a fallback path is not re-checked; default 2
        public double CoordinationTolerance; // m and rad of change before coordinating again; default 0.1
        public double FallbackRegionMargin;  // m beyond two radii: regions a fallback plan drops; default 0.5
        public double LeadInMinDistance;     // m: a sketch starting nearer needs no lead-in; default 0.05
        public double MaxScreenX;            // |x| limit of slaves' two-target framings; default 0.9
        public double SingleTargetScreenY;   // screen y of slaves' one-target framings; default 0.15
        public double StandbyScreenX;        // +-x of the targets for a slave standing by; default 0.3
        public double FrustumFarClip;        // m: reach of the master's shot as a region; default 40
        public double DronePrediction;       // s: other drones' planning boxes reach this far ahead; default 1
        public int PlanFromMotion;           // 1: replans start with the drone's velocity and acceleration; default 0
        // s, [0, 10]: framing goals planned for the targets predicted this far ahead at most
        // (the drone's time to meet its viewpoint, 0 if it cannot), the moving viewpoint
        // followed with feed-forward; 0: off (the default)
        public double AnticipationHorizon;

        public static DirectorSettings Default() { return Native.dc_default_director_settings(); }
    }

    /// <summary>dc_planning_stats: requested = adopted + superseded + discarded + still running.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct PlanningStats
    {
        public int Size;
        public int Pending;      // drones waiting for a plan after the last Step
        public long Requested;   // plans asked for
        public long Adopted;     // plans a drone took up (found or not)
        public long Superseded;  // dropped for a newer request of the same drone
        public long Discarded;   // dropped: the drone was removed or told to hold meanwhile
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern DirectorSettings dc_default_director_settings();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_director_set_settings(ContextHandle ctx, ref DirectorSettings s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_director_get_settings(ContextHandle ctx, ref DirectorSettings s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_director_get_planning_stats(ContextHandle ctx, ref PlanningStats s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_director_wait_for_plans(ContextHandle ctx, double timeoutSeconds);
    }
}
