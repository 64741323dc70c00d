// Unity's frame <-> dronecine's, in plain C# (no UnityEngine), so the same code runs in the
// editor, in a player and under mono's tests.
//
// Unity: left-handed, x right, y up, z forward; Transform.eulerAngles = (pitch, yaw, roll) in
// degrees, applied roll (z) first, then pitch (x), then yaw (y); yaw > 0 turns clockwise seen
// from above (+90 faces +x); pitch > 0 looks down.
// dronecine: right-handed, Z up; yaw 0 looks +Y, yaw > 0 turns counter-clockwise; tilt > 0
// looks up; camera rotation R = Rz(yaw) Rx(pitch + tilt) Ry(roll), columns (right, forward, up).
// The map is the mirror M: (x, y, z) -> (x, z, y) for points; a rotation R_u becomes M R_u M,
// which turns every angle's sign: yaw = -yaw_u, tilt = -pitch_u, roll = -roll_u.
// glTF and Godot are right-handed Y up, a different map: the scene's DC_UP_Y, not this class.
using System;

namespace DroneCine
{
    /// <summary>A Unity Vector3's value (x right, y up, z forward; metres if the scene is).</summary>
    public struct UnityVector3
    {
        public float x, y, z;
        public UnityVector3(float x, float y, float z) { this.x = x; this.y = y; this.z = z; }
        public override string ToString() { return "(" + x + ", " + y + ", " + z + ")"; }
    }

    /// <summary>A Unity Quaternion's value (x, y, z, w; Hamilton product, as Unity's).</summary>
    public struct UnityQuaternion
    {
        public float x, y, z, w;
        public UnityQuaternion(float x, float y, float z, float w) { this.x = x; this.y = y; this.z = z; this.w = w; }
        public static UnityQuaternion Identity { get { return new UnityQuaternion(0, 0, 0, 1); } }
        public override string ToString() { return "(" + x + ", " + y + ", " + z + ", " + w + ")"; }
    }

    /// <summary>Conversions between Unity's left-handed Y-up frame and dronecine's right-handed
    /// Z-up frame. Load Unity meshes with UpAxis.YLeft; convert poses with these.</summary>
    public static class UnityFrame
    {
        const double Deg = Math.PI / 180.0;

        public static Vec3 ToDronecine(UnityVector3 v) { return new Vec3(v.x, v.z, v.y); }
        public static UnityVector3 ToUnity(Vec3 p) { return new UnityVector3((float)p.X, (float)p.Z, (float)p.Y); }

        /// <summary>A facing (targets, obstacles): Unity yaw in degrees about +y to dronecine yaw in radians.</summary>
        public static double YawToDronecine(double unityYawDeg) { return -unityYawDeg * Deg; }
        /// <summary>dronecine yaw (radians) to Unity yaw (degrees about +y).</summary>
        public static double YawToUnity(double yaw) { return -yaw / Deg; }

        /// <summary>A Unity rotation as a dronecine camera pose: yaw, tilt (pitch + gimbal) and
        /// roll, radians. Exact for any rotation (tilt in [-pi/2, pi/2]).</summary>
        public static void ToDronecine(UnityQuaternion q, out double yaw, out double tilt, out double roll)
        {
            // dronecine's camera axes are Unity's local right, forward and up, mirrored.
            Vec3 right = Mirror(Rotate(q, 1, 0, 0));
            Vec3 forward = Mirror(Rotate(q, 0, 0, 1));
            Vec3 up = Mirror(Rotate(q, 0, 1, 0));
            // forward = (-sin(yaw) cos(tilt), cos(yaw) cos(tilt), sin(tilt));
            // right.z = -cos(tilt) sin(roll), up.z = cos(tilt) cos(roll).
            tilt = Math.Asin(Math.Max(-1.0, Math.Min(1.0, forward.Z)));
            double horizontal = Math.Sqrt(forward.X * forward.X + forward.Y * forward.Y);
            if (horizontal > 1e-9)
            {
                yaw = Math.Atan2(-forward.X, forward.Y);
                roll = Math.Atan2(-right.Z, up.Z);
            }
            else
            {
                // Looking straight up or down: yaw and roll turn about the same axis; put it all in yaw.
                roll = 0;
                yaw = forward.Z > 0 ? Math.Atan2(up.X, -up.Y) : Math.Atan2(-up.X, up.Y);
            }
        }

        /// <summary>A dronecine camera pose (radians) as the Unity rotation that looks the same way.</summary>
        public static UnityQuaternion ToUnity(double yaw, double tilt, double roll)
        {
            // M Rz(yaw) Rx(tilt) Ry(roll) M = Ry_u(-yaw) Rx_u(-tilt) Rz_u(-roll): Unity's Euler order.
            return Mul(Mul(Axis(0, 1, 0, -yaw), Axis(1, 0, 0, -tilt)), Axis(0, 0, 1, -roll));
        }

        /// <summary>A drone's pose in Unity: position and the camera rotation of yaw and tilt.</summary>
        public static UnityQuaternion ToUnity(DronePose pose) { return ToUnity(pose.Yaw, pose.Pitch + pose.Tilt, pose.Roll); }

        static Vec3 Mirror(Vec3 v) { return new Vec3(v.X, v.Z, v.Y); }

        static UnityQuaternion Axis(double x, double y, double z, double angle)
        {
            double s = Math.Sin(angle / 2);
            return new UnityQuaternion((float)(x * s), (float)(y * s), (float)(z * s), (float)Math.Cos(angle / 2));
        }

        static UnityQuaternion Mul(UnityQuaternion a, UnityQuaternion b)
        {
            return new UnityQuaternion(
                a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
                a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
        }

        // q v q*, in Unity's numbers (Unity's rotation matrices are the usual ones; left-handedness
        // is only how the axes are drawn).
        static Vec3 Rotate(UnityQuaternion q, double vx, double vy, double vz)
        {
            double n = Math.Sqrt((double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z + (double)q.w * q.w);
            if (!(n > 0)) throw new ArgumentException("quaternion has zero length: " + q, "q");
            double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
            // t = 2 (q.xyz x v); v' = v + w t + q.xyz x t
            double tx = 2 * (y * vz - z * vy), ty = 2 * (z * vx - x * vz), tz = 2 * (x * vy - y * vx);
            return new Vec3(vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx));
        }
    }
}
