#!/usr/bin/env bash
# Runs the C# smoke suite from the assembled Unity package, with the system's copies of the
# dependencies out of the search path: LD_LIBRARY_PATH empty, every non-glibc library that
# ldd resolves must come from the package, and mono loads the package's libdronecine.so.
set -euo pipefail
pkg=$1 samples=$2 mcs=$3 mono=$4 tests=$5 work=$6
plugins=$pkg/Plugins/x86_64
glibc='^(linux-vdso\.so|ld-linux-x86-64\.so|/lib64/ld-linux|libc\.so|libm\.so|libmvec\.so|libdl\.so|libpthread\.so|librt\.so|libresolv\.so|libutil\.so)'
fail() { echo "package_test: $*" >&2; exit 1; }

[ -f "$pkg/package.json" ] || fail "no package.json in $pkg"
for f in README.md CHANGELOG.md LICENSE.md Documentation~/DroneCine.md Samples~/DroneCineDirector/DroneCineDirector.cs; do
  [ -f "$pkg/$f" ] || fail "package lacks $f"
done
# Unity ignores an asset without a .meta in an immutable package; folders ending in ~ are not imported.
while IFS= read -r f; do
  [ -f "$f.meta" ] || fail "no .meta for ${f#$pkg/}"
done < <(find "$pkg" -mindepth 1 \( -name '*~' -prune \) -o \( ! -name '*.meta' -print \))
grep -q "Standalone: Linux64" "$plugins/libdronecine.so.meta" || fail "libdronecine.so.meta lacks the Linux64 import setting"

libs=0
for lib in "$plugins"/*; do
  case $lib in *.meta) continue ;; esac
  libs=$((libs + 1))
  readelf -d "$lib" | grep -q 'RUNPATH.*\[\$ORIGIN\]' || fail "$(basename "$lib") has no RUNPATH \$ORIGIN"
  while read -r name arrow path _; do
    [[ $name =~ $glibc ]] && continue
    [ "$arrow" = "=>" ] || fail "$(basename "$lib"): unexpected ldd line '$name $arrow $path'"
    [[ $path == "$plugins"/* ]] || fail "$(basename "$lib") needs $name, resolved outside the package: $path"
  done < <(LD_LIBRARY_PATH= ldd "$lib" | sed 's/^[[:space:]]*//')
done
echo "package_test: $libs libraries, every non-glibc dependency resolves inside the package"

rm -rf "$work" && mkdir -p "$work"
"$mcs" -nologo -langversion:7.2 -warnaserror+ -target:library -out:"$work/DroneCine.dll" "$pkg"/Runtime/*.cs
"$mcs" -nologo -langversion:7.2 -warnaserror+ -r:"$work/DroneCine.dll" -out:"$work/DroneCineSmoke.exe" \
  "$tests"/*.cs "$pkg/Samples~/DroneCineDirector/DirectorRig.cs"
cat > "$work/DroneCine.dll.config" <<XML
<configuration><dllmap dll="dronecine" target="$plugins/libdronecine.so"/></configuration>
XML
cd "$work"
env LD_LIBRARY_PATH= MONO_ENV_OPTIONS= "$mono" --debug "$work/DroneCineSmoke.exe" "$samples"
