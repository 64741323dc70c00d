// Through-the-lens and world-space manipulators against the loaded scene.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public sealed partial class Context
    {
        /// <summary>Applies one manipulation (see ManipulationKind) with push/pull against the
        /// loaded scene. A blocked manipulation is not an exception: result.Blocked is 1 and
        /// result.Pose is m.Previous.</summary>
        public ManipulationResult Manipulate(Manipulation m)
        {
            if (m.TargetCount < 0 || m.TargetCount > 2)
                throw new ArgumentException("TargetCount must be 0, 1 or 2, got " + m.TargetCount, "m");
            var result = new ManipulationResult();
            result.Size = Marshal.SizeOf(typeof(ManipulationResult));
            Check(Native.dc_manipulate(Handle, ref m, ref result));
            return result;
        }

        /// <summary>Manipulation of a two-target framing: start is also the previous pose.</summary>
        public ManipulationResult Manipulate(ManipulationKind kind, Vec3 a, Vec3 b, int selected, ManipulationPose start,
                                             Vec2 value, Camera camera, double tiltMin, double tiltMax, double safetyDistance)
        {
            var m = Manipulation.Default();
            m.Kind = kind;
            m.TargetCount = 2;
            m.TargetA = a;
            m.TargetB = b;
            m.Selected = selected;
            m.Start = start;
            m.Previous = start;
            m.Value = value;
            m.FovH = camera.FovH;
            m.Aspect = camera.Aspect;
            m.TiltMin = tiltMin;
            m.TiltMax = tiltMax;
            m.SafetyDistance = safetyDistance;
            return Manipulate(m);
        }

        public static string ManipulationKindName(ManipulationKind kind)
        {
            return Native.FromUtf8(Native.dc_manipulation_kind_name((int)kind));
        }
    }
}
