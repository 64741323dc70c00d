// Scene loading, queries and dynamic obstacles.
using System;

namespace DroneCine
{
    public sealed partial class Context
    {
        public void LoadScene(string path, SceneSettings settings)
        {
            if (path == null) throw new ArgumentNullException("path");
            Check(Native.dc_scene_load_file(Handle, Native.Utf8(path), ref settings));
        }

        public void LoadScene(string path) { LoadScene(path, SceneSettings.Default()); }

        public void LoadScene(double[] xyz, int[] indices, SceneSettings settings)
        {
            if (xyz == null) throw new ArgumentNullException("xyz");
            if (indices == null) throw new ArgumentNullException("indices");
            if (xyz.Length % 3 != 0) throw new ArgumentException("xyz length must be a multiple of 3", "xyz");
            if (indices.Length % 3 != 0) throw new ArgumentException("indices length must be a multiple of 3", "indices");
            Check(Native.dc_scene_load_arrays(Handle, xyz, xyz.Length / 3, indices, indices.Length / 3, ref settings));
        }

        public SceneInfo SceneInfo
        {
            get
            {
                var info = new SceneInfo();
                info.Size = System.Runtime.InteropServices.Marshal.SizeOf(typeof(SceneInfo));
                Check(Native.dc_scene_get_info(Handle, ref info));
                return info;
            }
        }

        public RayHit[] Raycast(Vec3[] origins, Vec3[] directions, double maxDistance)
        {
            if (origins == null || directions == null) throw new ArgumentNullException("origins/directions");
            if (origins.Length != directions.Length) throw new ArgumentException("origins and directions differ in length");
            var hits = new RayHit[origins.Length];
            Check(Native.dc_scene_raycast(Handle, origins, directions, origins.Length, maxDistance, hits));
            return hits;
        }

        public RayHit Raycast(Vec3 origin, Vec3 direction, double maxDistance)
        {
            return Raycast(new[] { origin }, new[] { direction }, maxDistance)[0];
        }

        public bool SegmentVisible(Vec3 a, Vec3 b)
        {
            int v;
            Check(Native.dc_scene_segment_visible(Handle, a, b, out v));
            return v != 0;
        }

        public double Clearance(Vec3 p)
        {
            double d;
            Vec3 c;
            Check(Native.dc_scene_clearance(Handle, p, out d, out c));
            return d;
        }

        public bool SphereCollides(Vec3 centre, double radius)
        {
            int c;
            Check(Native.dc_scene_sphere_collides(Handle, centre, radius, out c));
            return c != 0;
        }

        public double FreeVolume(int samples)
        {
            double v;
            Check(Native.dc_scene_free_volume(Handle, samples, out v));
            return v;
        }

        public ObstacleId AddObstacle(ObstacleDesc desc)
        {
            ObstacleId id;
            Check(Native.dc_obstacle_add(Handle, ref desc, out id));
            return id;
        }

        /// <summary>The obstacle's pose now and its velocity (m/s, world frame), which the
        /// director predicts it on with.</summary>
        public void SetObstaclePose(ObstacleId id, Vec3 centre, double yaw, Vec3 velocity)
        {
            if (id.IsNone) throw new ArgumentException("obstacle id is none", "id");
            Check(Native.dc_obstacle_set_pose(Handle, id, centre, yaw, velocity));
        }

        public void RemoveObstacle(ObstacleId id)
        {
            if (id.IsNone) throw new ArgumentException("obstacle id is none", "id");
            Check(Native.dc_obstacle_remove(Handle, id));
        }

        /// <summary>True if id names a live obstacle of this context.</summary>
        public bool IsValid(ObstacleId id) { return Native.dc_obstacle_is_valid(Handle, id) != 0; }

        public int ObstacleCount
        {
            get { int n; Check(Native.dc_obstacle_count(Handle, out n)); return n; }
        }
    }
}
