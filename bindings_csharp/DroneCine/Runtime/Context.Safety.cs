// Safety settings of a context: the margin every drone keeps, the prediction horizon and the
// last-line filter (docs/safety.md).
namespace DroneCine
{
    public sealed partial class Context
    {
        public SafetySettings Safety
        {
            get
            {
                var s = SafetySettings.Default();
                Check(Native.dc_safety_get(Handle, ref s));
                return s;
            }
            set { Check(Native.dc_safety_set(Handle, ref value)); }
        }
    }
}
