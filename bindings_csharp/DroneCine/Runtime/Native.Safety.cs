// P/Invoke for the safety area of dronecine.h: dc_safety_settings and the hazard kinds and
// flags of dc_drone_output. Metres, seconds.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public enum HazardKind : int { Static = 0, Obstacle = 1, Drone = 2, Bounds = 3, Region = 4, Target = 5 }

    [Flags]
    public enum SafetyFlags : int { None = 0, Filtered = 1, Dodging = 2, Escaping = 4, FramingHeld = 8 }

    /// <summary>dc_safety_settings; take it from Default() and change fields.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SafetySettings
    {
        public int Size;
        public double Margin;          // m beyond each drone's radius
        public double Horizon;         // s of constant-velocity prediction
        public double BrakeFraction;   // of g tan(max_tilt) counted on for braking
        public double TargetRadius;    // m, an actor's body radius
        public int Filter;             // 1: last-line filter on (default), 0: off
        public static SafetySettings Default() { return Native.dc_default_safety_settings(); }
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern SafetySettings dc_default_safety_settings();
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_safety_set(ContextHandle ctx, ref SafetySettings s);
        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)] internal static extern Status dc_safety_get(ContextHandle ctx, ref SafetySettings s);
    }
}
