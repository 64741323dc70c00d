// P/Invoke declarations mirroring plugin/include/dronecine/dronecine.h. Structs are blittable
// and sequential; no bool crosses the boundary; strings out come back as IntPtr.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public enum Status : int
    {
        Ok = 0, NullArgument = 1, InvalidArgument = 2, BadSettings = 3, UnknownId = 4, Io = 5,
        BadScene = 6, NoScene = 7, Cancelled = 8, Degenerate = 9, NotReady = 10, BadFormat = 11,
        Capacity = 12, Internal = 13
    }

    /// <summary>A mesh's frame: Z (dronecine's), Y (right-handed Y up: glTF, Godot), YLeft (left-handed Y up: Unity).</summary>
    public enum UpAxis : int { Z = 0, Y = 1, YLeft = 2 }
    public enum ShapeKind : int { Sphere = 0, Box = 1, Capsule = 2 }
    public enum HitKind : int { None = 0, Mesh = 1, Obstacle = 2 }

    [StructLayout(LayoutKind.Sequential)]
    public struct Vec3
    {
        public double X, Y, Z;
        public Vec3(double x, double y, double z) { X = x; Y = y; Z = z; }
        public override string ToString() { return "(" + X + ", " + Y + ", " + Z + ")"; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Vec2
    {
        public double X, Y;
        public Vec2(double x, double y) { X = x; Y = y; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SceneSettings
    {
        public int Size;
        public UpAxis UpAxis;
        public double Scale;
        public int HasFloor;
        public double FloorZ;
        public int HasCeiling;
        public double CeilingZ;
        public double BoundsMargin;
        public static SceneSettings Default() { return Native.dc_default_scene_settings(); }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SceneInfo
    {
        public int Size;
        public int TriangleCount;
        public int DroppedDegenerate;
        public int VertexCount;
        public Vec3 BoundsMin;
        public Vec3 BoundsMax;
        public double FloorZ;
        public double CeilingZ;
        public ulong ContentHash;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RayHit
    {
        public int Hit;
        public HitKind Kind;
        public double Distance;
        public Vec3 Point;
        public Vec3 Normal;
        public int Triangle;          // HitKind.Mesh: triangle index; -1 otherwise
        public ObstacleId Obstacle;   // HitKind.Obstacle: the obstacle hit; none otherwise
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ObstacleId
    {
        public int Index;
        public uint Generation;
        // Index is 1-based: 0 is "none" (DC_NULL_ID). Not none does not mean live: Context.IsValid.
        public bool IsNone { get { return Index == 0; } }
        public static ObstacleId None { get { return default(ObstacleId); } }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ObstacleDesc
    {
        public int Size;
        public ShapeKind Kind;
        public Vec3 Centre;
        public double Radius;
        public Vec3 HalfExtents;
        public double HalfHeight;
        public double Yaw;
        public static ObstacleDesc Default() { return Native.dc_default_obstacle_desc(); }
    }

    [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
    public delegate int ProgressCallback(double fraction, IntPtr phase, IntPtr user);

    internal static partial class Native
    {
        internal const string Lib = "dronecine";

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern int dc_abi_version();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern IntPtr dc_version_string();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern IntPtr dc_status_name(int s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_context_create(out IntPtr ctx);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern void dc_context_destroy(IntPtr ctx);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern IntPtr dc_last_error(ContextHandle ctx);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_last_status(ContextHandle ctx);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern SceneSettings dc_default_scene_settings();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_load_file(ContextHandle ctx, byte[] pathUtf8, ref SceneSettings s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_load_arrays(ContextHandle ctx, double[] xyz, int vertexCount, int[] indices, int triangleCount, ref SceneSettings s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_get_info(ContextHandle ctx, ref SceneInfo info);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_raycast(ContextHandle ctx, [In] Vec3[] origins, [In] Vec3[] dirs, int count, double maxDistance, [Out] RayHit[] hits);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_segment_visible(ContextHandle ctx, Vec3 a, Vec3 b, out int visible);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_clearance(ContextHandle ctx, Vec3 p, out double distance, out Vec3 closest);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_sphere_collides(ContextHandle ctx, Vec3 c, double radius, out int collides);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_scene_free_volume(ContextHandle ctx, int samples, out double m3);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern ObstacleDesc dc_default_obstacle_desc();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_obstacle_add(ContextHandle ctx, ref ObstacleDesc d, out ObstacleId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_obstacle_set_pose(ContextHandle ctx, ObstacleId id, Vec3 centre, double yaw, Vec3 velocity);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_obstacle_remove(ContextHandle ctx, ObstacleId id);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_obstacle_count(ContextHandle ctx, out int count);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern int dc_obstacle_is_valid(ContextHandle ctx, ObstacleId id);

        // UTF-8, NUL-terminated, for const char* parameters (mono's default marshalling is not UTF-8 everywhere).
        internal static byte[] Utf8(string s)
        {
            if (s == null) return null;
            var bytes = System.Text.Encoding.UTF8.GetBytes(s);
            var z = new byte[bytes.Length + 1];
            Array.Copy(bytes, z, bytes.Length);
            return z;
        }

        // Library-owned C string to managed; the library keeps ownership.
        internal static string FromUtf8(IntPtr p)
        {
            if (p == IntPtr.Zero) return "";
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) ++n;
            var buf = new byte[n];
            Marshal.Copy(p, buf, 0, n);
            return System.Text.Encoding.UTF8.GetString(buf);
        }
    }
}
