// Camera model, Drone Toric Space conversions, feasible orientation and framing metrics.
using System;

namespace DroneCine
{
    public sealed partial class Context
    {
        public Vec2[] Project(Camera cam, DronePose pose, Vec3[] points, out bool[] inFront)
        {
            if (points == null) throw new ArgumentNullException("points");
            var screen = new Vec2[points.Length];
            var front = new int[points.Length];
            Check(Native.dc_camera_project(Handle, ref cam, ref pose, points, points.Length, screen, front));
            inFront = Array.ConvertAll(front, f => f != 0);
            return screen;
        }

        public bool[] FrustumContains(Camera cam, DronePose pose, Vec3[] points)
        {
            if (points == null) throw new ArgumentNullException("points");
            var inside = new int[points.Length];
            Check(Native.dc_camera_frustum_contains(Handle, ref cam, ref pose, points, points.Length, inside));
            return Array.ConvertAll(inside, f => f != 0);
        }

        /// <summary>World position of a two-target DTS coordinate (safety distance ds, metres).</summary>
        public Vec3 DtsToWorld(Vec3 a, Vec3 b, double ds, DtsCoord c)
        {
            Vec3 p;
            Check(Native.dc_dts_to_world(Handle, a, b, ds, c, out p));
            return p;
        }

        /// <summary>DTS coordinate of p; onSurface is false when p lies on no surface (clamped).</summary>
        public DtsCoord DtsFromWorld(Vec3 a, Vec3 b, double ds, Vec3 p, out bool onSurface)
        {
            DtsCoord c;
            int on;
            Check(Native.dc_dts_from_world(Handle, a, b, ds, p, out c, out on));
            onSurface = on != 0;
            return c;
        }

        /// <summary>"Single": the one-target sphere of section 4.</summary>
        public Vec3 DtsSingleToWorld(Vec3 target, double yaw, double ds, DtsCoord c)
        {
            Vec3 p;
            Check(Native.dc_dts_single_to_world(Handle, target, yaw, ds, c, out p));
            return p;
        }

        public DtsCoord DtsSingleFromWorld(Vec3 target, double yaw, double ds, Vec3 p)
        {
            DtsCoord c;
            Check(Native.dc_dts_single_from_world(Handle, target, yaw, ds, p, out c));
            return c;
        }

        public double AlphaFromScreen(Vec2 a, Vec2 b, Camera cam)
        {
            double alpha;
            Check(Native.dc_dts_alpha_from_screen(Handle, a, b, ref cam, out alpha));
            return alpha;
        }

        public CameraRegion Region(double theta, out double lo, out double hi)
        {
            int r;
            Check(Native.dc_dts_region(Handle, theta, out r, out lo, out hi));
            return (CameraRegion)r;
        }

        public DtsSurfaceInfo GetSurfaceInfo(Vec3 a, Vec3 b, double ds, double alpha)
        {
            DtsSurfaceInfo info;
            Check(Native.dc_dts_get_surface_info(Handle, a, b, ds, alpha, out info));
            return info;
        }

        public OrientationResult SolveOrientation(Vec3 position, Vec3[] targets, Vec2[] desired, Camera cam,
                                                  OrientationSettings settings, out TargetResidual[] residuals)
        {
            if (targets == null) throw new ArgumentNullException("targets");
            if (desired == null) throw new ArgumentNullException("desired");
            if (targets.Length != desired.Length) throw new ArgumentException("targets and desired differ in length");
            residuals = new TargetResidual[targets.Length];
            OrientationResult r;
            Check(Native.dc_orientation_solve(Handle, position, targets, desired, targets.Length, ref cam, ref settings, out r, residuals));
            return r;
        }

        public FramingMetrics EvaluateFraming(Camera cam, DronePose pose, FramedTarget[] targets, FramingSpec[] specs,
                                              out FramingTargetMetrics[] perTarget)
        {
            if (targets == null) throw new ArgumentNullException("targets");
            if (specs == null) throw new ArgumentNullException("specs");
            if (targets.Length != specs.Length) throw new ArgumentException("targets and specs differ in length");
            perTarget = new FramingTargetMetrics[targets.Length];
            FramingMetrics m;
            Check(Native.dc_framing_evaluate(Handle, ref cam, ref pose, targets, specs, targets.Length, out m, perTarget));
            return m;
        }
    }
}
