// Copies library-owned arrays of blittable structs into caller arrays without allocating and
// without unsafe code: Marshal.PtrToStructure boxes every element, and Marshal.Copy only
// knows primitive arrays. So the bytes go native -> a reused byte[] -> the pinned target.
using System;
using System.Runtime.InteropServices;

namespace DroneCine
{
    internal sealed class BlittableCopy<T> where T : struct
    {
        static readonly int stride = Marshal.SizeOf(typeof(T));
        byte[] scratch = new byte[0];

        internal IntPtr Element(IntPtr first, int index) { return new IntPtr(first.ToInt64() + (long)index * stride); }

        // Copies count elements from p into target[0 .. count). target.Length >= count.
        internal void CopyOut(IntPtr p, T[] target, int count)
        {
            if (count <= 0 || p == IntPtr.Zero) return;
            int bytes = count * stride;
            if (scratch.Length < bytes) scratch = new byte[bytes];  // the one allocation, on growth
            Marshal.Copy(p, scratch, 0, bytes);
            var pin = GCHandle.Alloc(target, GCHandleType.Pinned);
            try { Marshal.Copy(scratch, 0, pin.AddrOfPinnedObject(), bytes); }
            finally { pin.Free(); }
        }

        // Index of the element whose leading id ({int32 index, uint32 generation}, offset 0)
        // matches, -1 if none; reads the two fields in place.
        internal int Find(IntPtr p, int count, int index, uint generation)
        {
            if (p == IntPtr.Zero) return -1;
            for (int i = 0; i < count; ++i)
            {
                IntPtr e = Element(p, i);
                if (Marshal.ReadInt32(e, 0) == index && unchecked((uint)Marshal.ReadInt32(e, 4)) == generation) return i;
            }
            return -1;
        }
    }
}
