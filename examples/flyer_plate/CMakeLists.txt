# SPDX-License-Identifier: MIT
# Each formulation's schemes are a translation unit of their own (about a minute each): OFF
# compiles --dim 2 only and refuses the others by name. The MPI stage of CI uses it
# (scripts/mpi-test.sh): its flyer-plate runs are all plane strain.
option(SHATTER_FLYER_ALL_DIMS "flyer_plate: compile --dim 1, axisymmetric and 3 besides 2" ON)
# OFF: --dim 1 and 2 only (with SHATTER_FLYER_ALL_DIMS), the others refused by name. CI's
# sanitizer build (scripts/sanitize.sh) uses it: of its example tests only one short 3D run
# reached run_3d.cpp and none run_axisymmetric.cpp (115 s of CPU there, 2026-12-25), whose
# library paths run sanitized in the Taylor bar's 3D and r-z runs and in tests/verification.
option(SHATTER_FLYER_3D "flyer_plate: compile --dim 3 and axisymmetric" ON)
set(flyer_3d OFF)
if(SHATTER_FLYER_ALL_DIMS AND SHATTER_FLYER_3D)
  set(flyer_3d ON)
  add_executable(flyer_plate main.cpp run_1d.cpp run_axisymmetric.cpp run_3d.cpp)
elseif(SHATTER_FLYER_ALL_DIMS)
  add_executable(flyer_plate main.cpp run_1d.cpp)
  target_compile_definitions(flyer_plate PRIVATE SHATTER_FLYER_NO_3D)
else()
  add_executable(flyer_plate main.cpp)
  target_compile_definitions(flyer_plate PRIVATE SHATTER_FLYER_2D_ONLY)
endif()
target_link_libraries(flyer_plate PRIVATE shatter::cases shatter_build_info CLI11::CLI11)
# Every kernel is a scheme of its own for each --dim, so --kernel multiplies the program's build
# time: OFF compiles the default kernel (Wendland C2) only, half the schemes, and refuses any
# other --kernel by name. The sanitizer build of CI uses it (scripts/sanitize.sh): the kernels
# differ only in the kernel function, whose own tests (tests/kernel) run there in full.
option(SHATTER_FLYER_ALL_KERNELS "flyer_plate: compile --kernel cubic-spline and wendland-c4" ON)
if(NOT SHATTER_FLYER_ALL_KERNELS)
  target_compile_definitions(flyer_plate PRIVATE SHATTER_FLYER_ONE_KERNEL)
endif()
# -DSHATTER_MPI=ON: the same program on the MPI communication policy (mpirun -np N flyer_plate).
if(SHATTER_MPI)
  target_link_libraries(flyer_plate PRIVATE shatter::mpi)
endif()
if(NOT SHATTER_BUILD_TESTS)
  return()
endif()
# What a new user meets first (issue 14, item 5), each in a second or less. Label example.
set(out ${CMAKE_CURRENT_BINARY_DIR}/test_out)
set(py /usr/bin/python3)
set(tests "")
macro(flyer_test name)
  add_test(NAME example_flyer_plate_${name} COMMAND ${ARGN})
  list(APPEND tests example_flyer_plate_${name})
endmacro()
function(expect name pass)  # a function: a macro would strip the regex's escapes once more
  set_tests_properties(example_flyer_plate_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${pass}")
endfunction()

# Runs: 1D with damage on and off (the chapter's shot), a 2D pair at a coarse spacing for the
# plots, a run that ends before the pulse arrives, flyer and target of two materials, 3D.
set(coarse2d --dim 2 --spacing 0.391e-3 --width 12e-3)
# 1d_on times its phases (--profile, profile.json): its ASCII twin below, run without, must hold
# the same values bit for bit (the timer does not touch the state).
flyer_test(1d_on flyer_plate --dim 1 --end-time 2e-6 --profile --out ${out}/1d_on)
flyer_test(1d_off flyer_plate --dim 1 --end-time 2e-6 --damage off --out ${out}/1d_off)
flyer_test(2d_on flyer_plate ${coarse2d} --out ${out}/2d_on)
flyer_test(2d_off flyer_plate ${coarse2d} --damage off --out ${out}/2d_off)
flyer_test(no_arrival flyer_plate --dim 1 --end-time 2e-7 --out ${out}/early)
flyer_test(two_materials flyer_plate --dim 1 --end-time 1.5e-6 --flyer-material steel4340-jc
           --target-material sic-jh1 --out ${out}/two)
set(runs_3d "")
set(out_3d "")
if(flyer_3d)
  flyer_test(3d flyer_plate --dim 3 --spacing 0.5e-3 --width 4e-3 --flyer-thickness 1e-3
             --target-thickness 2e-3 --end-time 0.1e-6 --out ${out}/3d)
  set(runs_3d example_flyer_plate_3d)
  set(out_3d ${out}/3d)
elseif(SHATTER_FLYER_ALL_DIMS)
  flyer_test(3d_not_built flyer_plate --dim axisymmetric --out ${out}/3d_not_built)
endif()
# The setup line (particles, bytes, dt, steps) before the run, and the first progress line at
# the start of stepping.
expect(2d_on "2D: 744 particles, [0-9.e+]+ springs, about [0-9.]+ [kMG]B of .* available, dt ~[0-9.e-]+ s, ~[0-9]+ steps.*\\[  0.0%\\] set up 744 particles")
expect(no_arrival "no arrival before the end \\(exact 5.1304e-07 s\\)")
if(flyer_3d)
  expect(3d "3D: 384 particles.*wrote")
elseif(SHATTER_FLYER_ALL_DIMS)
  expect(3d_not_built "this build has --dim 1 and 2 only .*, not --dim axisymmetric")
endif()
# summary.json: the spall figures only with a spall signal, the L1 difference under its name,
# both materials recorded, the first-pulse exact solution for two materials.
flyer_test(summary ${py} -c "import json, sys
def load(d): return json.load(open('${out}/' + d + '/summary.json'))
on, off, early, two = load('1d_on'), load('1d_off'), load('early'), load('two')
assert on['spall_signal'] and on['pullback_m_per_s'] > 20 and on['spall_stress_pa'] > 0.3e9, on
for s in (off, early):
    assert not s['spall_signal'] and s['pullback_m_per_s'] is None and s['spall_stress_pa'] is None, s
assert early['arrival_time_s'] is None, early
assert 'l1_error_vs_elastic' not in on and on['l1_difference_from_elastic'] > 0, on
p = two['parameters']
assert (p['flyer_material'], p['target_material']) == ('steel4340-jc', 'sic-jh1'), p
assert two['exact_solution'].startswith('first pulse'), two
print('summaries ok')")
# The plots check themselves (plot.py: legend outside the axes, no gaps between 2D markers).
flyer_test(plot_1d ${py} ${CMAKE_CURRENT_SOURCE_DIR}/plot.py ${out}/1d_on ${out}/1d_off)
flyer_test(plot_2d ${py} ${CMAKE_CURRENT_SOURCE_DIR}/plot.py ${out}/2d_on ${out}/2d_off)
# The output folders (issue 14, item 3), read back by Python's standard library alone: run.json
# in each, with the commit CMake configured at; every VTK frame well-formed binary appended data
# with the promised arrays; an ASCII twin of the 1D run holds bit-identical values; the last 2D
# frame equals final_state.csv.
flyer_test(1d_ascii flyer_plate --dim 1 --end-time 2e-6 --vtk-format ascii --out ${out}/1d_ascii)
flyer_test(outputs ${py} ${PROJECT_SOURCE_DIR}/tests/observe/check_outputs.py ${out}/1d_on
           ${out}/1d_off ${out}/2d_on ${out}/early ${out}/two ${out_3d} ${out}/1d_ascii
           --commit ${SHATTER_GIT_COMMIT} --ascii-twin ${out}/1d_on ${out}/1d_ascii
           --final-state ${out}/2d_on --profile ${out}/1d_on)
expect(outputs "the last frame matches final_state.csv")
set_tests_properties(example_flyer_plate_1d_on example_flyer_plate_1d_off
                     example_flyer_plate_2d_on example_flyer_plate_2d_off
                     example_flyer_plate_no_arrival example_flyer_plate_two_materials
                     ${runs_3d} example_flyer_plate_1d_ascii
                     PROPERTIES FIXTURES_SETUP flyer_runs)
set_tests_properties(example_flyer_plate_summary example_flyer_plate_plot_1d
                     example_flyer_plate_plot_2d example_flyer_plate_outputs
                     PROPERTIES FIXTURES_REQUIRED flyer_runs)

# Command-line errors: a readable message, never CLI11's 309-digit bound.
flyer_test(bad_spacing flyer_plate --spacing -1e-4)
expect(bad_spacing "--spacing: -1e-4 is out of range: must be > 0 \\[m\\]")
flyer_test(bad_velocity flyer_plate --velocity abc)
expect(bad_velocity "--velocity: 'abc' is not a number: expected a number > 0 \\[m/s\\]")
flyer_test(missing_value flyer_plate --velocity --dim 1)
expect(missing_value "--velocity: no value given \\(the next argument '--dim' is an option\\)")
flyer_test(bad_threads flyer_plate --threads 1.5)
expect(bad_threads "--threads: '1.5' is not a whole number")
set_tests_properties(example_flyer_plate_bad_spacing example_flyer_plate_bad_velocity
                     example_flyer_plate_missing_value PROPERTIES FAIL_REGULAR_EXPRESSION "179769")
# The Riemann dissipation from the command line: the elastic 1D pulse at 16 particles through
# the flyer (bench/README.md: L1 0.072 with minmod, kappa 2; 0.093 with the Monaghan
# viscosity), and its kernel restriction.
flyer_test(riemann_1d flyer_plate --dim 1 --material elastic --end-time 1.6e-6
           --dissipation riemann --out ${out}/riemann_1d)
expect(riemann_1d "L1 difference from the elastic pulse 0\\.07[0-9]")
flyer_test(riemann_kernel flyer_plate --dim 1 --dissipation riemann --kernel cubic-spline
           --out ${out}/riemann_kernel)
if(SHATTER_FLYER_ALL_KERNELS)
  expect(riemann_kernel "--dissipation riemann is built with the Wendland C2 kernel only")
else()
  expect(riemann_kernel "this build has the Wendland C2 kernel only")
endif()
# More threads than cores: accepted, with a warning.
cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
math(EXPR too_many "${cores} + 1")
flyer_test(threads_warning flyer_plate --dim 1 --end-time 1e-8 --threads ${too_many}
           --out ${out}/threads)
expect(threads_warning "warning: --threads ${too_many} is more than the ${cores} cores")
# A scene beyond the machine is refused before anything is allocated (2.3e10 particles).
if(flyer_3d)
  flyer_test(refused flyer_plate --dim 3 --spacing 1e-5 --out ${out}/refused)
  expect(refused "the scene needs 2.3[0-9]*e\\+10 particles.*not started")
endif()
# scripts/flyer-plate.sh --help describes the script and builds nothing: with cmake and apt
# shadowed by stand-ins that fail, and no setup line.
set(shims ${CMAKE_CURRENT_BINARY_DIR}/no_build_shims)
file(MAKE_DIRECTORY ${shims})
foreach(tool cmake apt-get dpkg-query)
  file(WRITE ${shims}/${tool} "#!/bin/sh\necho \"${tool} was called: BUILT\"\nexit 1\n")
  file(CHMOD ${shims}/${tool} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
       GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
flyer_test(script_help ${CMAKE_COMMAND} -E env "PATH=${shims}:$ENV{PATH}" bash
           ${PROJECT_SOURCE_DIR}/scripts/flyer-plate.sh --help)
expect(script_help "Usage: bash scripts/flyer-plate.sh.*2D plane")
set_tests_properties(example_flyer_plate_script_help PROPERTIES FAIL_REGULAR_EXPRESSION
                                                                "BUILT|setup-debian:")
set_tests_properties(${tests} PROPERTIES LABELS example TIMEOUT 60)
# A build with --dim 2 only (-DSHATTER_FLYER_ALL_DIMS=OFF, for the MPI tests: the example tests
# above run other formulations and need the whole program) refuses another --dim by name.
if(NOT SHATTER_FLYER_ALL_DIMS)
  add_test(NAME example_flyer_plate_dim_not_built COMMAND flyer_plate --dim 3 --out ${out}/dim3)
  set_tests_properties(example_flyer_plate_dim_not_built PROPERTIES
    PASS_REGULAR_EXPRESSION "this build has --dim 2 only .*, not --dim 3" LABELS mpi TIMEOUT 60)
endif()

# Under MPI: the 2D spall run on 2 ranks against the same program on one, to round-off in the
# free-surface history and the energies, the same damage and spall plane; the snapshot
# collection lists both ranks' pieces.
shatter_mpi_equal_test(flyer_plate_mpi flyer_plate OUT ${out}/mpi
  ARGS --dim 2 --spacing 0.25e-3 --width 20e-3 --end-time 2.5e-6 --snapshot-interval 1e-6
  CHECK "import csv, json
def rows(d, f): return [list(map(float, r)) for r in list(csv.reader(open('${out}/' + d + '/' + f)))[1:]]
def diff(f, scale_col):
    a, b = rows('mpi_np1', f), rows('mpi_np2', f)
    assert len(a) == len(b) and len(a) > 10, (f, len(a), len(b))
    scale = max(abs(r[scale_col]) for r in a)
    return max(abs(x - y) for p, q in zip(a, b) for x, y in zip(p, q)) / scale
dv, de = diff('free_surface_velocity.csv', 1), diff('energies.csv', 5)
one, two = (json.load(open('${out}/' + d + '/summary.json')) for d in ('mpi_np1', 'mpi_np2'))
print('relative difference: free surface %.3e, energies %.3e' % (dv, de))
# The CSV files hold 8 significant digits: a value 1e-14 off (tests/mpi) may round across a
# last digit, so one unit there (1e-7 of the largest) is what round-off can show.
assert dv < 1e-7 and de < 1e-7, (dv, de)
assert two['parameters']['mpi_ranks'] == 2 and one['parameters']['mpi_ranks'] == 1
for k in ('particles', 'steps', 'max_damage', 'broken_springs', 'spall_signal'):
    assert one[k] == two[k], (k, one[k], two[k])
assert abs(one['spall_plane_position_m'] - two['spall_plane_position_m']) < 1e-12, 'spall plane'
assert two['halo_bytes_per_step'] > 0 and one['halo_bytes_per_step'] == 0
fs = list(csv.reader(open('${out}/mpi_np2/final_state.csv')))
assert len(fs) - 1 == one['particles'], ('final state rows', len(fs) - 1)
pvd = open('${out}/mpi_np2/flyer_plate.pvd').read()
assert 'file=\"flyer_plate_0001.pvtp\"' in pvd, pvd[:400]
pvtp = open('${out}/mpi_np2/flyer_plate_0001.pvtp').read()
assert '<Piece Source=\"flyer_plate_0001_r1.vtp\"/>' in pvtp and 'Name=\"velocity\"' in pvtp, pvtp
piece = open('${out}/mpi_np2/flyer_plate_0001_r1.vtp', 'rb').read().split(b'<AppendedData')[0].decode()
point_data = piece.split('<PointData>')[1].split('</PointData>')[0]
assert pvtp.count('<PDataArray') - 1 == point_data.count('<DataArray') > 10, 'the .pvtp lists every array'
print('mpi run equals the one-process run')")
