// The managed face of a dc_context: a SafeHandle owns it, status codes become exceptions
// that carry the library's sentence. Partial: each area of the header adds its own file.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    public class DroneCineException : Exception
    {
        public Status Status { get; private set; }
        public DroneCineException(Status status, string message) : base(message) { Status = status; }
    }

    public sealed class ContextHandle : SafeHandle
    {
        public ContextHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        internal void Set(IntPtr p) { SetHandle(p); }
        protected override bool ReleaseHandle()
        {
            Native.dc_context_destroy(handle);
            return true;
        }
    }

    public sealed partial class Context : IDisposable
    {
        public const int ExpectedAbiVersion = 8;
        private readonly ContextHandle handle = new ContextHandle();

        /// <summary>Refuses a library whose ABI differs from the one this wrapper was written for.</summary>
        public static void CheckAbi()
        {
            int v;
            try { v = Native.dc_abi_version(); }
            catch (DllNotFoundException e)
            {
                throw new DroneCineException(Status.NotReady, "libdronecine could not be loaded: " + e.Message);
            }
            if (v != ExpectedAbiVersion)
                throw new DroneCineException(Status.BadSettings,
                    "libdronecine ABI version " + v + " does not match the wrapper's " + ExpectedAbiVersion +
                    " (library " + Version + "); struct layouts differ, rebuild one of them");
        }

        public static string Version { get { return Native.FromUtf8(Native.dc_version_string()); } }
        /// <summary>The library's name of a status ("DC_ERROR_IO"); any int is safe.</summary>
        public static string StatusName(Status s) { return Native.FromUtf8(Native.dc_status_name((int)s)); }

        public Context()
        {
            CheckAbi();
            IntPtr p;
            var s = Native.dc_context_create(out p);
            if (s != Status.Ok) throw new DroneCineException(s, "dc_context_create failed: " + s);
            handle.Set(p);
        }

        internal ContextHandle Handle
        {
            get
            {
                if (handle.IsClosed) throw new ObjectDisposedException("DroneCine.Context");
                return handle;
            }
        }

        /// <summary>Idempotent: disposing twice is harmless (Unity may do it).</summary>
        public void Dispose() { handle.Dispose(); }

        internal void Check(Status s)
        {
            if (s == Status.Ok) return;
            string msg = Native.FromUtf8(Native.dc_last_error(Handle));
            throw new DroneCineException(s, msg.Length > 0 ? msg : s.ToString());
        }

        internal static void RequireFinite(double v, string name)
        {
            if (double.IsNaN(v) || double.IsInfinity(v)) throw new ArgumentException(name + " is not finite: " + v, name);
        }
    }
}
