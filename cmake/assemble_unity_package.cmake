# Assembles the distributable Unity package (cmake -P): OUT/com.dronecine.dronecine/ and
# OUT/com.dronecine.dronecine-VERSION.tgz (npm layout: one top folder named package/).
# Inputs: SRC (bindings_csharp), LIB (the built libdronecine.so), OUT, PATCHELF, TAR.
# Every shared library libdronecine.so needs that is not part of glibc is copied beside it
# under its soname, and every copy's RUNPATH becomes $ORIGIN, so the loader finds them there.
# (Renaming them to *.so with patchelf --replace-needed broke symbol-version records.)
cmake_minimum_required(VERSION 3.22)
string(TIMESTAMP t0 "%s")
set(name com.dronecine.dronecine)
set(pkg ${OUT}/${name})
file(REMOVE_RECURSE ${pkg})
file(MAKE_DIRECTORY ${pkg}/Runtime ${pkg}/Plugins/x86_64)
file(READ ${SRC}/DroneCine/package.json manifest)
string(JSON version GET "${manifest}" version)

file(COPY ${SRC}/DroneCine/package.json DESTINATION ${pkg})
file(GLOB runtime ${SRC}/DroneCine/Runtime/*.cs ${SRC}/DroneCine/Runtime/*.asmdef)
file(COPY ${runtime} DESTINATION ${pkg}/Runtime)
file(COPY ${SRC}/package/README.md ${SRC}/package/CHANGELOG.md ${SRC}/package/LICENSE.md
     ${SRC}/package/Documentation~ ${SRC}/package/Samples~ DESTINATION ${pkg})

# ---- native libraries -------------------------------------------------------------------
# glibc's own libraries come with every Linux; everything else travels with the plugin.
set(glibc "^(ld-linux.*|libc|libm|libmvec|libdl|libpthread|librt|libresolv|libutil|libanl|libnsl|libBrokenLocale|libthread_db)\\.so")
file(GET_RUNTIME_DEPENDENCIES LIBRARIES ${LIB}
  RESOLVED_DEPENDENCIES_VAR deps UNRESOLVED_DEPENDENCIES_VAR missing
  PRE_EXCLUDE_REGEXES "${glibc}" POST_EXCLUDE_REGEXES "/(ld-linux[^/]*|libc|libm|libdl|libpthread|librt)\\.so")
if(missing)
  message(FATAL_ERROR "libdronecine.so needs libraries that cannot be found: ${missing}")
endif()
set(libs ${pkg}/Plugins/x86_64/libdronecine.so)
foreach(d ${deps})
  get_filename_component(real ${d} REALPATH)
  execute_process(COMMAND ${PATCHELF} --print-soname ${real} OUTPUT_VARIABLE so OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT so)
    get_filename_component(so ${d} NAME)
  endif()
  file(COPY_FILE ${real} ${pkg}/Plugins/x86_64/${so})
  list(APPEND libs ${pkg}/Plugins/x86_64/${so})
endforeach()
file(COPY_FILE ${LIB} ${pkg}/Plugins/x86_64/libdronecine.so)
foreach(l ${libs})
  execute_process(COMMAND ${PATCHELF} --set-rpath "$ORIGIN" ${l} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "patchelf ${l}: ${err}")
  endif()
endforeach()

# ---- .meta files: Unity ignores assets without one in an immutable (git/tarball) package --
function(guid_of rel out)
  string(MD5 h "${name}/${rel}")
  set(${out} ${h} PARENT_SCOPE)
endfunction()
function(write_meta path importer)
  file(RELATIVE_PATH rel ${pkg} ${path})
  guid_of("${rel}" g)
  file(WRITE ${path}.meta "fileFormatVersion: 2\nguid: ${g}\n${importer}")
endfunction()
set(tail "  userData: \n  assetBundleName: \n  assetBundleVariant: \n")
set(folder "folderAsset: yes\nDefaultImporter:\n  externalObjects: {}\n${tail}")
set(mono "MonoImporter:\n  externalObjects: {}\n  serializedVersion: 2\n  defaultReferences: []\n  executionOrder: 0\n  icon: {instanceID: 0}\n${tail}")
set(text "TextScriptImporter:\n  externalObjects: {}\n${tail}")
set(asmdef "AssemblyDefinitionImporter:\n  externalObjects: {}\n${tail}")
set(manifest_importer "PackageManifestImporter:\n  externalObjects: {}\n${tail}")
# Linux x86_64 only, Editor and Standalone; every other platform excluded.
set(plugin "PluginImporter:
  externalObjects: {}
  serializedVersion: 2
  iconMap: {}
  executionOrder: {}
  defineConstraints: []
  isPreloaded: 0
  isOverridable: 0
  isExplicitlyReferenced: 0
  validateReferences: 1
  platformData:
  - first:
      : Any
    second:
      enabled: 0
      settings:
        Exclude Editor: 0
        Exclude Linux64: 0
        Exclude OSXUniversal: 1
        Exclude Win: 1
        Exclude Win64: 1
  - first:
      Any: 
    second:
      enabled: 0
      settings: {}
  - first:
      Editor: Editor
    second:
      enabled: 1
      settings:
        CPU: x86_64
        DefaultValueInitialized: true
        OS: Linux
  - first:
      Standalone: Linux64
    second:
      enabled: 1
      settings:
        CPU: x86_64
  - first:
      Standalone: OSXUniversal
    second:
      enabled: 0
      settings:
        CPU: None
  - first:
      Standalone: Win
    second:
      enabled: 0
      settings:
        CPU: None
  - first:
      Standalone: Win64
    second:
      enabled: 0
      settings:
        CPU: None
${tail}")
foreach(d Runtime Plugins Plugins/x86_64)
  write_meta(${pkg}/${d} "${folder}")
endforeach()
file(GLOB cs ${pkg}/Runtime/*.cs)
foreach(f ${cs})
  write_meta(${f} "${mono}")
endforeach()
write_meta(${pkg}/Runtime/DroneCine.Runtime.asmdef "${asmdef}")
foreach(f README.md CHANGELOG.md LICENSE.md)
  write_meta(${pkg}/${f} "${text}")
endforeach()
write_meta(${pkg}/package.json "${manifest_importer}")
foreach(l ${libs})
  write_meta(${l} "${plugin}")
endforeach()

# ---- tarball ----------------------------------------------------------------------------
set(tgz ${OUT}/${name}-${version}.tgz)
execute_process(COMMAND ${TAR} -C ${OUT} --transform "s,^${name},package," -czf ${tgz} ${name} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "tar failed (${rc})")
endif()
file(SIZE ${tgz} bytes)
list(LENGTH libs nlibs)
string(TIMESTAMP t1 "%s")
math(EXPR secs "${t1} - ${t0}")
math(EXPR mb "${bytes} / 1048576")
message(STATUS "unity package: ${pkg} (${nlibs} libraries), ${tgz} ${mb} MiB, assembled in ${secs} s")
