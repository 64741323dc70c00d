// P/Invoke for the roadmap and planner area of dronecine.h: sphere roadmap build/cache,
// statistics, dynamic regions, framing-mode and sketch-mode plans. Metres, world frame Z up.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public enum CacheOutcome : int { NotUsed = 0, Loaded = 1, BuiltAndSaved = 2, Rebuilt = 3 }
    public enum PlanStatus : int { Exact = 0, Approximate = 1, NoPath = 2, InvalidStart = 3, InvalidGoal = 4, Timeout = 5 }
    public enum PlanMetric : int { Tau = 0, Euclidean = 1 }
    public enum PathKind : int { Framing = 0, Sketch = 1 }

    /// <summary>Marks progress callbacks for IL2CPP/AOT (Unity matches the attribute by name).</summary>
    [AttributeUsage(AttributeTargets.Method)]
    internal sealed class MonoPInvokeCallbackAttribute : Attribute
    {
        public MonoPInvokeCallbackAttribute(Type t) { }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RoadmapSettings
    {
        public int Size;
        public ulong Seed;
        public double DroneRadius;       // metres
        public double MinSphereRadius;   // metres
        public double MaxSphereRadius;   // metres
        public int CoverageSamples;
        public int MaxSpheres;
        public int FrontierSamples;
        public double MinPortalRadius;   // metres
        public int VisibilityRays;
        public double VisibilityRange;   // metres, 0 = all pairs
        public int Threads;
        public static RoadmapSettings Default() { return Native.dc_default_roadmap_settings(); }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RoadmapStats
    {
        public int Size;
        public int SphereCount;
        public int NodeCount;
        public int EdgeCount;
        public double MeanSphereRadius;
        public double MeanVisibility;
        public double BuildSeconds;
        public CacheOutcome CacheOutcome;
        public int BlockedNodes;
        public int BlockedSpheres;
        public int UnreachableNodes;
        public ulong SceneHash;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Sphere { public Vec3 Centre; public double Radius; }

    [StructLayout(LayoutKind.Sequential)]
    public struct Portal
    {
        public Vec3 Centre;
        public Vec3 Normal;
        public double Radius;  // 0 at inserted start/goal points
        public int SphereA;
        public int SphereB;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RoadmapEdge { public int A, B, Sphere; }

    /// <summary>Half-space Normal . x &lt;= Offset.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Plane
    {
        public Vec3 Normal;
        public double Offset;
        public Plane(Vec3 n, double offset) { Normal = n; Offset = offset; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct DroneMotion
    {
        public int Enabled;
        public Vec3 Velocity;          // m/s
        public double MaxSpeed;        // m/s
        public double MaxAcceleration; // m/s^2
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct FramingPlanRequest
    {
        public int Size;
        public PlanMetric Metric;
        public Vec3 Start;
        public Vec3 Goal;
        public int TargetCount;
        public Vec3 TargetA;
        public Vec3 TargetB;
        public double TargetYaw;
        public double SafetyDistance;
        public double OcclusionWeight;
        public DroneMotion Motion;
        public int MaxExpansions;
        public static FramingPlanRequest Default() { return Native.dc_default_framing_plan_request(); }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SketchPlanRequest
    {
        public int Size;
        public double ResampleStep;  // metres
        public int Window;
        public DroneMotion Motion;
        public int MaxExpansions;
        public static SketchPlanRequest Default() { return Native.dc_default_sketch_plan_request(); }
    }

    [StructLayout(LayoutKind.Sequential)]
    internal struct PlanResultRaw
    {
        public int Size;
        public int Status;
        public int PointCount;
        public double Cost;
        public double Length;
        public int Expansions;
        public IntPtr Points;
        public IntPtr Portals;
        public IntPtr Nodes;
        public IntPtr SketchIndex;
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern RoadmapSettings dc_default_roadmap_settings();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_build(ContextHandle ctx, ref RoadmapSettings s, byte[] cachePathUtf8, ProgressCallback progress, IntPtr user);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_get_stats(ContextHandle ctx, ref RoadmapStats stats);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_cache_message(ContextHandle ctx, out IntPtr message);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_get_spheres(ContextHandle ctx, [Out] Sphere[] output, int capacity, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_get_nodes(ContextHandle ctx, [Out] Portal[] output, int capacity, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_get_edges(ContextHandle ctx, [Out] RoadmapEdge[] output, int capacity, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_get_node_flags(ContextHandle ctx, [Out] int[] output, int capacity, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_sphere_visibility(ContextHandle ctx, int a, int b, out double visibility);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_set_regions(ContextHandle ctx, [In] Plane[] planes, [In] int[] planeCounts, int regionCount);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_roadmap_update(ContextHandle ctx);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern FramingPlanRequest dc_default_framing_plan_request();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern SketchPlanRequest dc_default_sketch_plan_request();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_plan_framing(ContextHandle ctx, ref FramingPlanRequest r, ref PlanResultRaw result);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_plan_sketch(ContextHandle ctx, [In] Vec3[] points, int count, ref SketchPlanRequest r, ref PlanResultRaw result);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_plan_check(ContextHandle ctx, int kind, out int valid, out int firstBadSegment);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern IntPtr dc_plan_status_name(int status);
    }
}
