// Every struct of dronecine.h against its C# mirror: sizes and field offsets come from a table
// the build generates from the header (cmake/generate_layout_table.cmake compiles and runs a
// C program of sizeof/offsetof lines), so nothing here is copied by hand.
using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Runtime.InteropServices;

namespace DroneCine.Smoke
{
    public static class LayoutSmoke
    {
        // C names whose C# mirror is not the PascalCase of the C name.
        static readonly Dictionary<string, string> TypeNames = new Dictionary<string, string>
        {
            { "dc_command", "DroneCommand" },
            { "dc_plan_result", "PlanResultRaw" },  // internal: copied into PlannedPath
        };
        static readonly Dictionary<string, string> FieldNames = new Dictionary<string, string>
        {
            { "dc_framing_info.name", "NameUtf8" },
            { "dc_manipulation.targets", "TargetA" },
        };

        static string Pascal(string snake)
        {
            return string.Concat(snake.Split('_').Where(p => p.Length > 0).Select(p => char.ToUpperInvariant(p[0]) + p.Substring(1)));
        }

        // Arrays whose elements the wrapper names instead of numbering: the first element's field.
        static readonly Dictionary<string, string> NamedElements = new Dictionary<string, string>
        {
            { "DroneOutput.Clearance", "ClearanceStatic" },  // clearance[dc_hazard_kind]
        };

        // C arrays are mirrored element by element: framed[2] -> Framed0, targets[2] -> Target0.
        static string ArrayMirror(Type t, string pascal, bool array)
        {
            if (!array) return pascal;
            string named;
            if (NamedElements.TryGetValue(t.Name + "." + pascal, out named)) return named;
            if (t.GetField(pascal + "0") != null) return pascal + "0";
            if (pascal.EndsWith("s") && t.GetField(pascal.Substring(0, pascal.Length - 1) + "0") != null)
                return pascal.Substring(0, pascal.Length - 1) + "0";
            return pascal;
        }

        static Type Mirror(string cName)
        {
            string cs;
            if (!TypeNames.TryGetValue(cName, out cs)) cs = Pascal(cName.Substring(3));
            return typeof(Context).Assembly.GetType("DroneCine." + cs);
        }

        static string Table()
        {
            string path = Environment.GetEnvironmentVariable("DC_LAYOUT_TABLE");
            if (string.IsNullOrEmpty(path)) throw new Exception("DC_LAYOUT_TABLE is not set (ctest sets it to build/csharp/layout_table.txt)");
            return File.ReadAllText(path);
        }

        [Smoke] public static void EveryHeaderStructMatchesItsMirror()
        {
            var problems = new List<string>();
            int structs = 0, fields = 0;
            foreach (var line in Table().Split('\n').Select(l => l.Trim()).Where(l => l.Length > 0))
            {
                var cols = line.Split(' ');
                string key = cols[0];
                int value = int.Parse(cols[1]);
                int dot = key.IndexOf('.');
                string cName = dot < 0 ? key : key.Substring(0, dot);
                Type t = Mirror(cName);
                if (t == null)
                {
                    if (dot < 0) problems.Add(cName + " has no C# mirror");
                    continue;
                }
                if (dot < 0)
                {
                    ++structs;
                    int size = Marshal.SizeOf(t);
                    if (size != value) problems.Add(cName + ": sizeof " + value + ", Marshal.SizeOf(" + t.Name + ") " + size);
                    continue;
                }
                string cField = key.Substring(dot + 1);
                bool array = cField.Contains("[");
                if (array) cField = cField.Substring(0, cField.IndexOf('['));
                string csField;
                if (!FieldNames.TryGetValue(cName + "." + cField, out csField))
                    csField = ArrayMirror(t, Pascal(cField), array);
                if (t.GetField(csField) == null && t.GetField(csField, System.Reflection.BindingFlags.NonPublic | System.Reflection.BindingFlags.Instance) == null)
                {
                    problems.Add(cName + "." + cField + ": no field " + t.Name + "." + csField);
                    continue;
                }
                ++fields;
                int off = Marshal.OffsetOf(t, csField).ToInt32();
                if (off != value) problems.Add(cName + "." + cField + ": offsetof " + value + ", " + t.Name + "." + csField + " at " + off);
            }
            if (problems.Count > 0) throw new Exception(problems.Count + " layout mismatches:\n      " + string.Join("\n      ", problems));
            Assert.True(structs >= 40, "the table covers the header's structs, got " + structs);
            Console.WriteLine("    (" + structs + " structs, " + fields + " fields checked)");
        }
    }
}
