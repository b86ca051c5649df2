# The families, in report order: one line each. Everything else about a family follows
# from its name and the files it has (CONTRIBUTING.md): the registries below are generated
# from this list, and every folder's CMakeLists builds the family's files from it.
#
#   rayrobust_family(NAME [SPECS spec...] [LISTS list...] [KERNEL_RC params] [AGREEMENT_RC params])
#
# SPECS: its family specs in verify/families/NAME.hpp (default: NameSpec, capitalised);
# LISTS: its lists of correct variants in kernels/NAME_variants.hpp (default: NAME_variants);
# KERNEL_RC, AGREEMENT_RC: RapidCheck parameters of its kernel test and its oracle
# agreement test (tests/kernels/NAME_test.cpp, tests/oracle/NAME_oracle_agreement_test.cpp).
set(RAYROBUST_FAMILIES "" CACHE INTERNAL "")

function(rayrobust_family name)
  cmake_parse_arguments(ARG "" "KERNEL_RC;AGREEMENT_RC" "SPECS;LISTS" ${ARGN})
  if(NOT ARG_SPECS)
    string(SUBSTRING ${name} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${name} 1 -1 rest)
    set(ARG_SPECS ${first}${rest}Spec)
  endif()
  if(NOT ARG_LISTS)
    set(ARG_LISTS ${name}_variants)
  endif()
  set(RAYROBUST_FAMILIES ${RAYROBUST_FAMILIES} ${name} CACHE INTERNAL "")
  set(RAYROBUST_FAMILY_${name}_SPECS ${ARG_SPECS} CACHE INTERNAL "")
  set(RAYROBUST_FAMILY_${name}_LISTS ${ARG_LISTS} CACHE INTERNAL "")
  set(RAYROBUST_FAMILY_${name}_KERNEL_RC "${ARG_KERNEL_RC}" CACHE INTERNAL "")
  set(RAYROBUST_FAMILY_${name}_AGREEMENT_RC "${ARG_AGREEMENT_RC}" CACHE INTERNAL "")
endfunction()

rayrobust_family(triangle AGREEMENT_RC "max_success=5000")
rayrobust_family(sphere AGREEMENT_RC "max_success=3000")
rayrobust_family(plane SPECS RayPlaneSpec LinePlaneSpec LISTS plane_variants line_variants
                 AGREEMENT_RC "max_success=2000")
rayrobust_family(quadric AGREEMENT_RC "max_success=2000")
rayrobust_family(convex KERNEL_RC "max_success=5000" AGREEMENT_RC "max_success=2000")
rayrobust_family(cylinder KERNEL_RC "max_success=5000" AGREEMENT_RC "max_success=2000")
rayrobust_family(aabb KERNEL_RC "max_success=5000" AGREEMENT_RC "max_success=2000")
rayrobust_family(bsphere KERNEL_RC "max_success=5000" AGREEMENT_RC "max_success=2000")
rayrobust_family(obb KERNEL_RC "max_success=2000" AGREEMENT_RC "max_success=1000")
rayrobust_family(kdop KERNEL_RC "max_success=2000" AGREEMENT_RC "max_success=1000")
rayrobust_family(bezier KERNEL_RC "max_success=300" AGREEMENT_RC "max_success=60")
rayrobust_family(bilinear KERNEL_RC "max_success=2000" AGREEMENT_RC "max_success=300")

# The two generated registries (build/<preset>/generated/): the kernels' (every variants
# header and the lists of correct variants, for the FMA build) and the verifier's (every
# spec header, the secondary surfaces that exist, and the specs in order).
function(rayrobust_write_family_registries dir)
  set(kernel_includes "")
  set(lists "")
  set(spec_includes "")
  set(specs "")
  foreach(f ${RAYROBUST_FAMILIES})
    string(APPEND kernel_includes "#include \"rayrobust/kernels/${f}_variants.hpp\"\n")
    foreach(l ${RAYROBUST_FAMILY_${f}_LISTS})
      list(APPEND lists "kernels::${l}")
    endforeach()
    string(APPEND spec_includes "#include \"rayrobust/verify/families/${f}.hpp\"\n")
    if(EXISTS ${PROJECT_SOURCE_DIR}/src/rayrobust/verify/secondary/${f}.hpp)
      string(APPEND spec_includes "#include \"rayrobust/verify/secondary/${f}.hpp\"\n")
    endif()
    list(APPEND specs ${RAYROBUST_FAMILY_${f}_SPECS})
  endforeach()
  list(JOIN lists ", " lists)
  list(JOIN specs ", " specs)
  set(banner "// Generated from cmake/Families.cmake by CMake: edit that list, not this file.")
  file(CONFIGURE OUTPUT ${dir}/rayrobust_kernel_families.hpp CONTENT
       "${banner}\n#pragma once\n\n${kernel_includes}\n// The lists of correct variants, family by family.\n#define RAYROBUST_CORRECT_VARIANT_LISTS ${lists}\n")
  file(CONFIGURE OUTPUT ${dir}/rayrobust_family_specs.hpp CONTENT
       "${banner}\n#pragma once\n\n${spec_includes}\n// Every family spec, in report order.\n#define RAYROBUST_FAMILY_SPECS ${specs}\n")
endfunction()
rayrobust_write_family_registries(${CMAKE_BINARY_DIR}/generated)
