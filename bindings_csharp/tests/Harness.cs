// A tiny test harness (no NUnit on Debian's mono by default): each [Smoke] method is a test;
// the run ends with "N passed, M failed" and a non-zero exit code on failure.
using System;
using System.Linq;
using System.Reflection;

namespace DroneCine.Smoke
{
    [AttributeUsage(AttributeTargets.Method)]
    public sealed class SmokeAttribute : Attribute { }

    public static class Assert
    {
        public static void True(bool c, string what) { if (!c) throw new Exception("expected true: " + what); }
        public static void Near(double a, double b, double tol, string what)
        {
            if (!(Math.Abs(a - b) <= tol)) throw new Exception(what + ": " + a + " is not within " + tol + " of " + b);
        }
        public static DroneCineException Throws(Status expected, Action a, string what)
        {
            try { a(); }
            catch (DroneCineException e)
            {
                if (e.Status != expected) throw new Exception(what + ": expected " + expected + ", got " + e.Status + " (" + e.Message + ")");
                if (string.IsNullOrEmpty(e.Message)) throw new Exception(what + ": exception without a sentence");
                return e;
            }
            throw new Exception(what + ": expected DroneCineException " + expected + ", nothing thrown");
        }
    }

    public static class Program
    {
        public static string Samples = "../../samples";

        public static int Main(string[] args)
        {
            if (args.Length > 0) Samples = args[0];
            string filter = args.Length > 1 ? args[1] : "";
            int passed = 0, failed = 0;
            var tests = typeof(Program).Assembly.GetTypes().SelectMany(t => t.GetMethods(BindingFlags.Public | BindingFlags.Static))
                .Where(m => m.GetCustomAttributes(typeof(SmokeAttribute), false).Length > 0)
                .Where(m => (m.DeclaringType.Name + "." + m.Name).Contains(filter))
                .OrderBy(m => m.DeclaringType.Name + "." + m.Name);
            foreach (var m in tests)
            {
                string name = m.DeclaringType.Name + "." + m.Name;
                try
                {
                    m.Invoke(null, null);
                    ++passed;
                    Console.WriteLine("[ PASS ] " + name);
                }
                catch (TargetInvocationException e)
                {
                    ++failed;
                    Console.WriteLine("[ FAIL ] " + name + ": " + e.InnerException.Message);
                }
            }
            Console.WriteLine(passed + " passed, " + failed + " failed");
            return failed == 0 && passed > 0 ? 0 : 1;
        }
    }
}
