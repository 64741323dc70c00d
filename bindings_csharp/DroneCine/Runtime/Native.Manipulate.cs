// P/Invoke for the manipulate area of dronecine.h: through-the-lens and world-space
// manipulators with push/pull collision avoidance. Radians and metres, world frame Z up.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public enum ManipulationKind : int
    {
        ViewAngle = 0,   // value = (dPhi, dTheta) added to the start's DTS angles
        Position = 1,    // value = new screen position of the selected target
        Dolly = 2,       // value.X = new size / start size of the selected target, > 0
        Forward = 3,     // value.X metres along the horizontal heading
        Left = 4,        // value.X metres to the camera's left
        Up = 5,          // value.X metres along world Z
        Pan = 6,         // value.X radians of yaw (positive turns left)
        Tilt = 7,        // value.X radians added to the view tilt
        GimbalTilt = 8   // value.X absolute gimbal tilt, radians
    }

    /// <summary>A hovering drone's pose: roll and pitch are zero.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ManipulationPose
    {
        public Vec3 Position;  // metres
        public double Yaw;     // radians, 0 looks +Y
        public double Tilt;    // radians, positive looks up
        public ManipulationPose(Vec3 p, double yaw, double tilt) { Position = p; Yaw = yaw; Tilt = tilt; }
        public override string ToString() { return Position + " yaw " + Yaw + " tilt " + Tilt; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Manipulation
    {
        public int Size;
        public ManipulationKind Kind;
        public int TargetCount;     // 0, 1 or 2
        public int Selected;        // index of the manipulated target
        public Vec3 TargetA;        // targets[0]
        public Vec3 TargetB;        // targets[1]
        public double SafetyDistance; // metres
        public double DroneRadius;    // metres
        public double FovH;           // radians
        public double Aspect;
        public double TiltMin, TiltMax; // radians
        public ManipulationPose Start;
        public ManipulationPose Previous;
        public Vec2 Value;
        public static Manipulation Default() { return Native.dc_default_manipulation(); }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ManipulationResult
    {
        public int Size;
        public int Moved;        // 1 if Pose differs from Previous
        public int Pushed;       // 1 if push/pull slid the wanted viewpoint to a free point
        public int Blocked;      // 1 if no free viewpoint: Pose = Previous
        public int Exact;        // 1 if the features are met exactly
        public int ControlSpace; // position manipulator: a CameraRegion; else -1
        public ManipulationPose Pose;
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Manipulation dc_default_manipulation();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_manipulate(ContextHandle ctx, ref Manipulation m, ref ManipulationResult result);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern IntPtr dc_manipulation_kind_name(int kind);
    }
}
