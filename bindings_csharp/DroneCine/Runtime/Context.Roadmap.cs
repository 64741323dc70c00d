// Roadmap build (with progress and cancellation), statistics, regions and path planning.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    /// <summary>A planned polyline, copied out of the library (stays valid after later calls).</summary>
    public sealed class PlannedPath
    {
        public PlanStatus Status;
        public Vec3[] Points;
        public Portal[] Portals;
        public int[] Nodes;        // roadmap node per point; -1 start, -2 goal
        public int[] SketchIndex;  // sketch plans only, else null
        public double Cost;
        public double Length;      // metres
        public int Expansions;
        public bool Found { get { return Status == PlanStatus.Exact || Status == PlanStatus.Approximate; } }
    }

    public sealed partial class Context
    {
        /// <summary>Returns true to cancel the build.</summary>
        public delegate bool RoadmapProgress(double fraction, string phase);

        static readonly ProgressCallback progressThunk = OnProgress;

        // What the GCHandle carries through native code: the user's callback and the exception
        // it threw, kept to be re-thrown once the native call has returned.
        sealed class ProgressState
        {
            internal RoadmapProgress Callback;
            internal Exception Thrown;
        }

        [MonoPInvokeCallback(typeof(ProgressCallback))]
        static int OnProgress(double fraction, IntPtr phase, IntPtr user)
        {
            var state = (ProgressState)GCHandle.FromIntPtr(user).Target;
            if (state.Thrown != null) return 1;
            try { return state.Callback(fraction, Native.FromUtf8(phase)) ? 1 : 0; }
            catch (Exception e)
            {
                // An exception must not unwind through native code: stop the build now and
                // re-throw it to BuildRoadmap's caller when the native call has returned.
                state.Thrown = e;
                return 1;
            }
        }

        /// <summary>Builds the roadmap or loads it from cachePath (null: no cache). A cancel keeps the previous roadmap
        /// and throws DroneCineException with Status.Cancelled. An exception thrown by progress stops the build the
        /// same way (the previous roadmap stays) and is re-thrown here, with its own type and stack trace.</summary>
        public void BuildRoadmap(RoadmapSettings settings, string cachePath = null, RoadmapProgress progress = null)
        {
            byte[] path = cachePath == null ? null : Native.Utf8(cachePath);
            if (progress == null)
            {
                Check(Native.dc_roadmap_build(Handle, ref settings, path, null, IntPtr.Zero));
                return;
            }
            var state = new ProgressState { Callback = progress };
            var gc = GCHandle.Alloc(state);
            Status s;
            try { s = Native.dc_roadmap_build(Handle, ref settings, path, progressThunk, GCHandle.ToIntPtr(gc)); }
            finally { gc.Free(); }
            if (state.Thrown != null)
            {
                if (s != Status.Ok) Native.dc_last_error(Handle);  // the cancel sentence is not the caller's error
                System.Runtime.ExceptionServices.ExceptionDispatchInfo.Capture(state.Thrown).Throw();
            }
            Check(s);
        }

        public RoadmapStats RoadmapStats
        {
            get
            {
                var s = new RoadmapStats();
                s.Size = Marshal.SizeOf(typeof(RoadmapStats));
                Check(Native.dc_roadmap_get_stats(Handle, ref s));
                return s;
            }
        }

        public string RoadmapCacheMessage
        {
            get
            {
                IntPtr p;
                Check(Native.dc_roadmap_cache_message(Handle, out p));
                return Native.FromUtf8(p);
            }
        }

        delegate Status Fetch<T>(ContextHandle ctx, T[] output, int capacity, out int count);

        T[] FetchAll<T>(Fetch<T> get)
        {
            int n;
            var s = get(Handle, null, 0, out n);
            if (s != Status.Ok && s != Status.Capacity) Check(s);
            if (s == Status.Capacity) Native.dc_last_error(Handle);  // the size query's expected status
            var arr = new T[n];
            if (n > 0) Check(get(Handle, arr, n, out n));
            return arr;
        }

        public Sphere[] RoadmapSpheres() { return FetchAll<Sphere>(Native.dc_roadmap_get_spheres); }
        public Portal[] RoadmapNodes() { return FetchAll<Portal>(Native.dc_roadmap_get_nodes); }
        public RoadmapEdge[] RoadmapEdges() { return FetchAll<RoadmapEdge>(Native.dc_roadmap_get_edges); }
        /// <summary>Per node: bit 0 blocked by an obstacle or region, bit 1 unreachable for the last plan's motion.</summary>
        public int[] RoadmapNodeFlags() { return FetchAll<int>(Native.dc_roadmap_get_node_flags); }

        public double SphereVisibility(int a, int b)
        {
            double v;
            Check(Native.dc_roadmap_sphere_visibility(Handle, a, b, out v));
            return v;
        }

        /// <summary>Replaces the convex no-fly regions; each region is an array of half-spaces. null or empty clears.</summary>
        public void SetRoadmapRegions(Plane[][] regions)
        {
            if (regions == null || regions.Length == 0)
            {
                Check(Native.dc_roadmap_set_regions(Handle, null, null, 0));
                return;
            }
            var counts = new int[regions.Length];
            int total = 0;
            for (int i = 0; i < regions.Length; ++i)
            {
                if (regions[i] == null) throw new ArgumentNullException("regions[" + i + "]");
                counts[i] = regions[i].Length;
                total += counts[i];
            }
            var planes = new Plane[total];
            int at = 0;
            foreach (var r in regions) { Array.Copy(r, 0, planes, at, r.Length); at += r.Length; }
            Check(Native.dc_roadmap_set_regions(Handle, planes, counts, regions.Length));
        }

        public void UpdateRoadmap() { Check(Native.dc_roadmap_update(Handle)); }

        public PlannedPath PlanFraming(FramingPlanRequest request)
        {
            var raw = new PlanResultRaw();
            raw.Size = Marshal.SizeOf(typeof(PlanResultRaw));
            Check(Native.dc_plan_framing(Handle, ref request, ref raw));
            return Copy(raw);
        }

        public PlannedPath PlanSketch(Vec3[] sketch, SketchPlanRequest request)
        {
            if (sketch == null) throw new ArgumentNullException("sketch");
            var raw = new PlanResultRaw();
            raw.Size = Marshal.SizeOf(typeof(PlanResultRaw));
            Check(Native.dc_plan_sketch(Handle, sketch, sketch.Length, ref request, ref raw));
            return Copy(raw);
        }

        /// <summary>True if the last path of that kind is still safe; firstBadSegment is -1 then.</summary>
        public bool CheckPath(PathKind kind, out int firstBadSegment)
        {
            int valid;
            Check(Native.dc_plan_check(Handle, (int)kind, out valid, out firstBadSegment));
            return valid != 0;
        }

        public static string PlanStatusName(PlanStatus s) { return Native.FromUtf8(Native.dc_plan_status_name((int)s)); }

        static T[] CopyArray<T>(IntPtr p, int n) where T : struct
        {
            if (p == IntPtr.Zero) return null;
            var arr = new T[n];
            int size = Marshal.SizeOf(typeof(T));
            for (int i = 0; i < n; ++i) arr[i] = (T)Marshal.PtrToStructure(new IntPtr(p.ToInt64() + (long)i * size), typeof(T));
            return arr;
        }

        static int[] CopyInts(IntPtr p, int n)
        {
            if (p == IntPtr.Zero) return null;
            var arr = new int[n];
            Marshal.Copy(p, arr, 0, n);
            return arr;
        }

        static PlannedPath Copy(PlanResultRaw raw)
        {
            var path = new PlannedPath();
            path.Status = (PlanStatus)raw.Status;
            path.Cost = raw.Cost;
            path.Length = raw.Length;
            path.Expansions = raw.Expansions;
            path.Points = CopyArray<Vec3>(raw.Points, raw.PointCount) ?? new Vec3[0];
            path.Portals = CopyArray<Portal>(raw.Portals, raw.PointCount) ?? new Portal[0];
            path.Nodes = CopyInts(raw.Nodes, raw.PointCount) ?? new int[0];
            path.SketchIndex = CopyInts(raw.SketchIndex, raw.PointCount);
            return path;
        }
    }
}
