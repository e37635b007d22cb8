# Unit tests (label unit): laws, geometry, parameters.
add_executable(cfm_unit_tests
  laws/cfm_law_test.cc
  laws/mixed_mode_potential_test.cc
  laws/law_registry_test.cc
  laws/rate_dependent_test.cc
  laws/rate_step_check_test.cc
  laws/micro_parameters_test.cc
  laws/vector_exp_test.cc
  laws/bilinear_test.cc
  calibration/design_test.cc
  mesh/orientation_test.cc
  mesh/gmsh_reader_test.cc)
target_link_libraries(cfm_unit_tests PRIVATE cfm_core cfm_laws GTest::gtest_main ${GMSH_LIBRARY})
target_compile_definitions(cfm_unit_tests PRIVATE CFM_SCENE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/scenes/data")
include(GoogleTest)
gtest_discover_tests(cfm_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Verification against analytical solutions (label verification).
foreach(name wave vibration interface_energy time_step patch loads kernels rotation spinning_disc follower impact incline pile tools energy_monitor energy_locator quasi_static prestress absorbing probes fragments checkpoint)
  add_executable(verify_${name} verification/${name}_test.cc)
  target_link_libraries(verify_${name} PRIVATE cfm_core cfm_laws GTest::gtest_main)
  target_compile_definitions(verify_${name} PRIVATE CFM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/verification/data")
  gtest_discover_tests(verify_${name} PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)
endforeach()

# Results independent of the mesh file's numbering (reads the default scene).
add_executable(verify_numbering verification/numbering_test.cc)
target_link_libraries(verify_numbering PRIVATE cfm_input cfm_laws GTest::gtest_main)
target_compile_definitions(verify_numbering PRIVATE CFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(verify_numbering PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# The particle generator: spacing, saturation, seeds, coverage, boundary groups.
add_executable(verify_particles verification/particles_test.cc)
target_link_libraries(verify_particles PRIVATE cfm_core cfm_laws GTest::gtest_main)
gtest_discover_tests(verify_particles PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# Entries set over a parameter file (cfm run --set).
add_executable(verify_settings verification/settings_test.cc)
target_link_libraries(verify_settings PRIVATE cfm_input cfm_laws cfm_monitors GTest::gtest_main)
target_compile_definitions(verify_settings PRIVATE CFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(verify_settings PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# Measurements as an extension point: a test monitor registers itself here.
add_executable(verify_monitors verification/monitors_test.cc)
target_link_libraries(verify_monitors PRIVATE cfm_input cfm_laws cfm_monitors GTest::gtest_main)
target_compile_definitions(verify_monitors PRIVATE CFM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(verify_monitors PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# Scene-level checks through the executable.
add_test(NAME bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/bad_inputs.sh $<TARGET_FILE:cfm-solver>)
add_test(NAME default_scene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/default_scene.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm)
add_test(NAME double_tooth COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/double_tooth.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/double_tooth.prm)
add_test(NAME tool_curve COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tool_curve.sh $<TARGET_FILE:cfm-solver>)
add_test(NAME input_checks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/input_checks.sh $<TARGET_FILE:cfm-solver>)
add_test(NAME interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/interrupt.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm 1)
add_test(NAME brazilian COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/brazilian.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/brazilian_disc.prm)
add_test(NAME params COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/params.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/rocks/augig_granite.prm)
add_test(NAME joint_shear COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/joint_shear.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/joint_shear.prm ${CMAKE_CURRENT_SOURCE_DIR}/scenes/data)
add_test(NAME elastic_brazilian COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/elastic_brazilian.sh $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/elastic_brazilian.prm)
add_test(NAME elastic_uniaxial COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/elastic_uniaxial.sh $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/elastic_uniaxial.prm)
add_test(NAME pmma_strip_ri COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/pmma_strip_ri.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm)
add_test(NAME pmma_strip_bilinear COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/pmma_strip_ri.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm bilinear)
add_test(NAME law_tool COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/law_tool.sh $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR})
add_test(NAME sliding_joint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sliding_joint.sh $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sliding_joint.prm)
# A straight Mode-I crack on an isotropic (Delaunay) mesh runs along its slit; the
# same scene on a Frontal-Delaunay mesh is run beside it and its numbers printed.
add_test(NAME mode1_direction COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mode1_direction.sh $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mode1/plate.prm 6)
set_tests_properties(bad_inputs default_scene double_tooth tool_curve input_checks interrupt params brazilian elastic_brazilian elastic_uniaxial sliding_joint joint_shear pmma_strip_ri pmma_strip_bilinear law_tool mode1_direction PROPERTIES LABELS verification)
# The calibration end to end on CI-sized specimens; it runs two laboratory runs at
# a time, so ctest counts it as two processors.
add_test(NAME calibrate_small COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/calibrate_small.sh $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/calibration)
set_tests_properties(calibrate_small PROPERTIES LABELS reference PROCESSORS 2 TIMEOUT 1500)
# Held after fracture (issue 8): loads held 10x past the end of crack growth, the
# energy must hold. The default scene and a fragmenting 400-cell plate (done by
# ~200 us), also on 2 ranks and with contact. On its Frontal-Delaunay mesh (before
# issue 10) the default scene's crack ended between 80 and 100 us depending on
# rounding alone (a 1e-10 change of k_t: 230-238 of ~240 points broken at 80 us with
# the kernel before the law registry, 182-230 with it, 230-234 at 100 us); on the
# Delaunay mesh 258 of 266 are broken at 40 us, the last at 70 us: t_r = 800 us / 5
# lies past both arrests, the end of the run 8x past the old one, 11x the new one.
set(held ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held_after_fracture.sh)
add_test(NAME held_default_scene COMMAND bash ${held} $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm 800e-6 1 "" 0.2)
add_test(NAME held_plate400 COMMAND bash ${held} $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 2e-3)
add_test(NAME held_plate400_contact COMMAND bash ${held} $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 2e-3 1 contact)
add_test(NAME held_plate400_2_ranks COMMAND bash ${held} $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 2e-3 2)
# k_s = 0.1 k_t, c_c = 3.1 t_c (Augig granite's ratios) with the mixed-mode potential.
add_test(NAME held_granite400_potential COMMAND bash ${held} $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/granite400_potential.prm 2e-3)
set_tests_properties(held_default_scene held_plate400 held_plate400_contact held_granite400_potential PROPERTIES LABELS verification)
set_tests_properties(held_plate400_2_ranks PROPERTIES LABELS "verification;mpi" PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# Field frames on several ranks (per-rank model: VTU pieces and .pvtu, parallel
# HDF5 and .xdmf) hold the values of one rank's frames, cell by cell; ParaView's
# readers open them where ParaView is installed.
add_executable(cfm-field-compare io/field_compare.cc)
target_include_directories(cfm-field-compare SYSTEM PRIVATE ${HDF5_MPI_INCLUDE_DIR})
target_link_libraries(cfm-field-compare PRIVATE ${HDF5_MPI_LIBRARY} MPI::MPI_CXX)
find_program(PVBATCH NAMES pvbatch pvbatch3.11)
add_test(NAME mpi_field_output_2_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_output_ranks.sh
         $<TARGET_FILE:cfm-solver> $<TARGET_FILE:cfm-field-compare> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm 2 "${PVBATCH}"
         --set "Simulation/End time [s] = 40e-6" --set "Output/Field output interval [s] = 10e-6")
set_tests_properties(mpi_field_output_2_ranks PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The Quick-start scene's output opens in ParaView's readers, where ParaView is
# installed (not a build dependency: apt-get install python3-paraview enables it).
if(PVBATCH)
  add_test(NAME paraview_open COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/paraview_open.sh
           $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm ${PVBATCH})
  set_tests_properties(paraview_open PROPERTIES LABELS verification)
endif()

# Checkpoint and restart (issue 11, item 5): a run continued from its checkpoint
# equals the uninterrupted run bit for bit (time_series.csv, probes' and monitors'
# CSVs byte for byte, summary.json, field frames value for value), after a crash
# (SIGKILL: rows and frames past the checkpoint dropped), an interrupt (SIGINT) and
# a run to an earlier End time continued to the scene's; another scene or rank
# count is refused. The fragmenting plate with contact, crack and fragment monitors
# and a probe; the laboratory specimens with platens (friction, local damping, the
# guard; the Brazilian disc ends early by its monitor); on 2 ranks the replicated
# and the per-rank model (HDF5 frames).
set(restart_check python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/restart_check.py $<TARGET_FILE:cfm-solver> $<TARGET_FILE:cfm-field-compare>)
set(restart_plate ${CMAKE_CURRENT_SOURCE_DIR}/scenes/restart/plate400_contact.prm)
add_test(NAME restart_after_crash COMMAND ${restart_check} ${restart_plate} 1 250e-6 --kill)
add_test(NAME restart_after_interrupt COMMAND ${restart_check} ${restart_plate} 1 120e-6 --interrupt)
add_test(NAME restart_to_later_end_time COMMAND ${restart_check} ${restart_plate} 1 120e-6)
set(laboratory_restart --set "Output/Checkpoint interval [s] = 0.4e-3" --set "Output/Field output interval [s] = 0.25e-3")
add_test(NAME restart_compression COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/calibration/small_compression.prm 1 1e-3
         ${laboratory_restart} --set "Output/Monitors = energy, tool forces, boundary forces, compression, failure modes, quasi-static, law fields")
add_test(NAME restart_brazilian COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/calibration/small_brazilian.prm 1 0.7e-3 --interrupt
         ${laboratory_restart} --set "Output/Monitors = energy, tool forces, boundary forces, brazilian, failure modes, quasi-static, law fields")
set_tests_properties(restart_after_crash restart_after_interrupt restart_to_later_end_time restart_compression restart_brazilian
  PROPERTIES LABELS verification)
add_test(NAME mpi_restart_2_ranks COMMAND ${restart_check} ${restart_plate} 2 120e-6 --interrupt --set "Simulation/Contact = false"
         --set "Simulation/MPI model = replicated")
add_test(NAME mpi_restart_per_rank_2_ranks COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 2 120e-6 --kill
         --set "Simulation/MPI model = per rank" --set "Output/Field format = hdf5" --set "Simulation/End time [s] = 300e-6"
         --set "Output/Checkpoint interval [s] = 50e-6" --set "Output/Field output interval [s] = 30e-6"
         --set "Output/Monitors = energy, boundary forces, failure modes, fragments, crack tip, law fields")
# Restart on another rank count (the per-rank model, and the default auto: the
# whole model on 1 rank): the fragmenting plate written on 2 ranks (killed)
# continued on 3, written on 3 continued on 1, and written on 1 (whole model)
# continued on 2, equal to the uninterrupted run to 1e-10 (restart_check.py
# --restart-ranks).
add_test(NAME mpi_restart_2_ranks_on_3 COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 2 120e-6 --kill
         --restart-ranks 3 --set "Simulation/MPI model = per rank" --set "Output/Field format = hdf5" --set "Simulation/End time [s] = 300e-6"
         --set "Output/Checkpoint interval [s] = 50e-6" --set "Output/Field output interval [s] = 30e-6"
         --set "Output/Monitors = energy, boundary forces, failure modes, fragments, crack tip, law fields")
add_test(NAME mpi_restart_3_ranks_on_1 COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 3 120e-6
         --restart-ranks 1 --set "Simulation/MPI model = per rank" --set "Simulation/End time [s] = 300e-6"
         --set "Output/Checkpoint interval [s] = 50e-6" --set "Output/Field output interval [s] = 30e-6"
         --set "Output/Monitors = energy, fragments, crack tip")
add_test(NAME mpi_restart_1_rank_on_2 COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm 1 120e-6
         --restart-ranks 2 --set "Simulation/End time [s] = 300e-6" --set "Output/Checkpoint interval [s] = 50e-6"
         --set "Output/Field output interval [s] = 30e-6" --set "Output/Monitors = energy, fragments, crack tip")
# R6's strip (elastic halves: nodes shared by cells of several ranks, their
# forces summed over the ranks; a running crack; a probe sampled between steps,
# interpolated between snapshots that are each rank's share) on the default
# model, written on 2 ranks and continued on 3.
add_test(NAME mpi_restart_pmma_strip_2_ranks_on_3 COMMAND ${restart_check} ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm 2 12e-6
         --restart-ranks 3 --set "Interface upper-lower/Law = RI" --set "Simulation/End time [s] = 30e-6"
         --set "Output/Checkpoint interval [s] = 5e-6" --set "Output/Write fields = false"
         --set "Probe left/Points = 10, 8.5" --set "Probe left/Interval [s] = 0.37e-6"
         --set "Probe left/Quantities = displacement, velocity, stress")
# Contact on another rank count (its surfaces rebuilt, a fresh search, the pairs'
# history by the nodes' keys): the fragmenting plate with contact written on 2
# ranks (killed) continued on 3, written on 1 (the whole model) continued on 2,
# and the compression specimen (platens with friction, 61 pairs at most, local
# damping) written on 2 continued on 1; to 1e-10 of the uninterrupted run but
# for contact's search counters (restart_check.py).
add_test(NAME mpi_restart_contact_2_ranks_on_3 COMMAND ${restart_check} ${restart_plate} 2 120e-6 --kill
         --restart-ranks 3 --set "Simulation/MPI model = per rank" --set "Simulation/End time [s] = 300e-6"
         --set "Output/Checkpoint interval [s] = 50e-6")
add_test(NAME mpi_restart_contact_1_rank_on_2 COMMAND ${restart_check} ${restart_plate} 1 120e-6
         --restart-ranks 2 --set "Simulation/End time [s] = 300e-6" --set "Output/Checkpoint interval [s] = 50e-6")
add_test(NAME mpi_restart_compression_2_ranks_on_1 COMMAND ${restart_check} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/calibration/small_compression.prm 2 1e-3
         --restart-ranks 1 ${laboratory_restart}
         --set "Output/Monitors = energy, tool forces, boundary forces, compression, failure modes, quasi-static, law fields")
set_tests_properties(mpi_restart_2_ranks_on_3 mpi_restart_3_ranks_on_1 mpi_restart_1_rank_on_2 mpi_restart_pmma_strip_2_ranks_on_3
  mpi_restart_contact_2_ranks_on_3 mpi_restart_contact_1_rank_on_2 mpi_restart_compression_2_ranks_on_1 PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
set_tests_properties(mpi_restart_2_ranks mpi_restart_per_rank_2_ranks PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Reference cases of the thesis, small versions (label reference).
add_test(NAME reproduce_R1_quick COMMAND cfm-solver reproduce R1 --quick --output ${CMAKE_CURRENT_BINARY_DIR}/reproduce_R1)
add_test(NAME reproduce_R2 COMMAND cfm-solver reproduce R2 --output ${CMAKE_CURRENT_BINARY_DIR}/reproduce_R2)
add_test(NAME reproduce_R5_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reproduce_r5.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm ${CMAKE_CURRENT_SOURCE_DIR}/scenes/data)
add_test(NAME reproduce_R6_quick COMMAND cfm-solver reproduce R6 --quick --prm-dir ${CMAKE_SOURCE_DIR}/prm --output ${CMAKE_CURRENT_BINARY_DIR}/reproduce_R6)
set_tests_properties(reproduce_R6_quick PROPERTIES LABELS reference PROCESSORS 2)
set_tests_properties(reproduce_R1_quick reproduce_R2 PROPERTIES LABELS reference)
set_tests_properties(reproduce_R5_quick PROPERTIES LABELS reference PROCESSORS 2)

# The same answers on 2 MPI ranks as on 1 (label mpi). The replicated MPI model
# is named: the default on several ranks (auto) is the per-rank model, which the
# mpi_per_rank_* tests check; mpi_default_scene_auto_2 runs the default.
set(replicated --set "Simulation/MPI model = replicated")
foreach(scene wave vibration interface_pull)
  add_test(NAME mpi_${scene} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
           $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/${scene}.prm ${replicated})
endforeach()
add_test(NAME mpi_default_scene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm ${replicated})
add_test(NAME mpi_default_scene_auto_2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm)
# A dynamic crack (R6's strip, RI, the quick mesh, 30 us) with the crack tip monitor
# and a probe in each half of the strip (one point each: CMake lists cannot
# carry the ';' of a point list).
add_test(NAME mpi_pmma_strip_probes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm ${replicated}
         --set "Interface upper-lower/Law = RI" --set "Simulation/End time [s] = 30e-6"
         --set "Output/Write fields = false"
         --set "Probe left/Points = 10, 8.5" --set "Probe left/Interval [s] = 0.37e-6"
         --set "Probe left/Quantities = displacement, velocity, stress"
         --set "Probe right/Points = 26, 7" --set "Probe right/Interval [s] = 0.37e-6"
         --set "Probe right/Quantities = displacement, velocity, stress")
# A rate law (RD-F on the quick mesh, 30 us: 139 points fail, the pole guard caps
# 57,000 point-steps) to 1e-10 as every scene. Its opening rate is a difference
# quotient, so the round-off by which the ranks' sums differ enters it divided by
# dt: with a lag of one step (what `auto` picks for xi = 1 here) that is 1e-5
# relative in the interface energy, and R6's xi = 0.2 bracket (unbounded slope at
# rest) amplifies it further (1.3e-6 with its auto lag). With a lag of 1 us and
# xi = 1 the two agree to 1e-10: what this test checks, i.e. that every rank
# runs each point's law on the same state.
add_test(NAME mpi_pmma_strip_rate_law COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm ${replicated}
         --set "Interface upper-lower/Law = RD-F" --set "Interface upper-lower/Strength rate exponent xi = 1"
         --set "Interface upper-lower/Opening rate relaxation time [s] = 1e-6"
         --set "Simulation/End time [s] = 30e-6" --set "Output/Write fields = false")
set_tests_properties(mpi_pmma_strip_rate_law mpi_default_scene_auto_2 PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# The same with each rank holding only its METIS part of the model (issue 11):
# 2 and 4 ranks, the default scene on 3 (the issue's), and R6's strip (elastic
# halves with shared nodes on the partition boundary, breakable interfaces
# between them; from rest, pulled apart over 10 us: the static start on ranks is
# mpi_static_start_*). The runs agree with 1 rank as the replicated ones do: the state
# is the same to the bit (the node sums run in the whole model's order), only
# the reductions over ranks differ in their last digits.
set(per_rank --set "Simulation/MPI model = per rank")
foreach(scene wave vibration interface_pull)
  foreach(ranks 2 4)
    add_test(NAME mpi_per_rank_${scene}_${ranks} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
             $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/${scene}.prm --ranks ${ranks} ${per_rank})
    list(APPEND per_rank_tests mpi_per_rank_${scene}_${ranks})
  endforeach()
endforeach()
add_test(NAME mpi_per_rank_default_scene_3 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm --ranks 3 ${per_rank})
add_test(NAME mpi_per_rank_pmma_strip_2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm --ranks 2 ${per_rank}
         --set "Interface upper-lower/Law = RI" --set "Simulation/End time [s] = 30e-6"
         --set "Initial state/Type = rest"
         --set "Boundary top/y = 0.14e-3 * min(t / 10e-6, 1)" --set "Boundary bottom/y = -0.14e-3 * min(t / 10e-6, 1)")
# Absorbing boundaries on a part (a part holds its own cells' boundary edges; an
# elastic node on the partition boundary gets the rest of its dashpot through the
# shared-force exchange): the strip's wave, elastic, into dashpots on its right
# end and along its bottom (3.6 J of 4.9 J absorbed by 1.2 ms; leaving the
# exchange out puts the 2-rank run 7e-10 off). Probes on a part: a point and the
# vertices of the strip's right side (both halves' copies of a vertex: the
# cell of the whole model's choice), on 3 ranks.
foreach(ranks 2 4)
  add_test(NAME mpi_per_rank_absorbing_${ranks} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
           $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/wave.prm --ranks ${ranks} ${per_rank}
           --set "Region body/Type = elastic" --set "Simulation/End time [s] = 1.2e-3"
           --set "Boundary right/Type = absorbing" --set "Boundary bottom/Type = absorbing")
  list(APPEND per_rank_tests mpi_per_rank_absorbing_${ranks})
endforeach()
add_test(NAME mpi_per_rank_probes_3 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm --ranks 3 ${per_rank}
         --set "Interface upper-lower/Law = RI" --set "Simulation/End time [s] = 30e-6"
         --set "Output/Write fields = false"
         --set "Probe left/Points = 10, 8.5" --set "Probe left/Interval [s] = 0.37e-6"
         --set "Probe left/Quantities = displacement, velocity, stress"
         --set "Probe edge/Curve = right" --set "Probe edge/Interval [s] = 1e-6"
         --set "Probe edge/Quantities = displacement, velocity, stress")
list(APPEND per_rank_tests mpi_per_rank_probes_3)
# A damped-relaxation start on the parts (the two blocks pulled 2 um and held): the
# same 19,000 relaxation steps (the stop reads the global unbalanced-force ratio),
# the same stored energy, the run after it to 1e-10.
add_test(NAME mpi_relaxed_start_2_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/interface_pull.prm --ranks 2 ${per_rank}
         --set "Initial state/Type = damped relaxation" --set "Boundary right/Type = displacement"
         --set "Boundary right/x = 2e-6" --set "Simulation/End time [s] = 4e-4")
list(APPEND per_rank_tests mpi_relaxed_start_2_ranks)
# The fragment and crack-tip monitors on parts (bodies joined over the ranks
# through the cells they share, the tip and start of equal candidates the
# greatest in (x, y), the fronts' ends summed at shared vertices, the records
# gathered to rank 0): the 400-cell plate pulled apart and held, which breaks
# into pieces (no contact: the warning that says so is compared too) with no
# crack start given; on 2 and 3 ranks of the per-rank model and on 2 of the
# replicated one. fragments.csv, crack_points.csv and the summary's entries equal
# those of 1 rank.
set(fragmenting_plate --set "Simulation/End time [s] = 200e-6" --set "Output/Monitors = energy, fragments, crack tip")
foreach(ranks 2 3)
  add_test(NAME mpi_per_rank_fragments_${ranks} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
           $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm --ranks ${ranks}
           ${per_rank} ${fragmenting_plate})
  list(APPEND per_rank_tests mpi_per_rank_fragments_${ranks})
endforeach()
add_test(NAME mpi_fragments_2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_equal.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/held/plate400.prm --ranks 2 ${replicated} ${fragmenting_plate})
list(APPEND per_rank_tests mpi_fragments_2)
# A broken mesh on 2 ranks (read on rank 0 alone, mesh::read_gmsh_on_root): every
# rank stops with rank 0's message and exit code 2, on either MPI model.
add_test(NAME mpi_bad_mesh_2_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_bad_mesh.sh $<TARGET_FILE:cfm-solver> 2)
list(APPEND per_rank_tests mpi_bad_mesh_2_ranks)
set_tests_properties(${per_rank_tests} mpi_per_rank_default_scene_3 mpi_per_rank_pmma_strip_2 PROPERTIES
  LABELS mpi PROCESSORS 2 ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# The static start on ranks (issue 11, item 6): a per-rank model solves K u = f on
# the distributed model with Trilinos (MUMPS by default; CG + ML and KLU chosen) and
# holds the state 1 rank finds with CHOLMOD: two blocks pre-pulled 2 um and held
# (fully supported) on 2 and 4 ranks, and R6's pre-strained strip, free in x (its
# rigid translation pinned at the node 1 rank pins), 30 us of its crack.
set(static_ranks bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/static_ranks.sh $<TARGET_FILE:cfm-solver>)
set(pulled_and_held --set "Initial state/Type = static" --set "Boundary right/Type = displacement"
    --set "Boundary right/x = 2e-6" --set "Simulation/End time [s] = 4e-4")
add_test(NAME mpi_static_start_2_ranks COMMAND ${static_ranks} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/interface_pull.prm 2 ${pulled_and_held})
add_test(NAME mpi_static_start_4_ranks_cg_ml COMMAND ${static_ranks} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/interface_pull.prm 4 ${pulled_and_held}
         --set "Initial state/Linear solver = cg-ml")
add_test(NAME mpi_static_start_pmma_strip_2 COMMAND ${static_ranks} ${CMAKE_SOURCE_DIR}/prm/pmma_strip.prm 2
         --set "Initial state/Linear solver = amesos-klu"
         --set "Interface upper-lower/Law = RI" --set "Simulation/End time [s] = 30e-6"
         --set "Output/Monitors = energy, boundary forces, law fields" --set "Output/Write fields = false")
# A pre-cracked specimen cut into free pieces: each body's free rigid modes are
# found over the ranks (the whole mesh's bodies) and pinned at the nodes 1 rank
# pins (the probes see a pin elsewhere: 6.7e-2 of the largest displacement);
# with gravity the piece free in y has no equilibrium and every rank count stops
# with the same message.
add_test(NAME mpi_static_start_cut_pieces_3 COMMAND ${static_ranks} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/cut_blocks.prm 3)
add_test(NAME mpi_static_no_equilibrium_2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/static_no_equilibrium.sh $<TARGET_FILE:cfm-solver> 2)
# R1's own mesh on 2 ranks: the crack-tip forces of 1 process (CHOLMOD) to 1e-7.
add_test(NAME mpi_reproduce_R1_quick_2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/r1_ranks.sh $<TARGET_FILE:cfm-solver> 2)
set_tests_properties(mpi_static_start_2_ranks mpi_static_start_4_ranks_cg_ml mpi_static_start_pmma_strip_2
  mpi_static_start_cut_pieces_3 mpi_static_no_equilibrium_2 mpi_reproduce_R1_quick_2 PROPERTIES
  LABELS mpi PROCESSORS 2 ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# Contact across ranks (issue 11, item 3): each rank pairs its own nodes with its
# own edges and the edges its neighbours send it at each search; N ranks give the
# answers of 1 rank within the scene's own round-off band (mpi_contact.py: 10x
# the distance of a 1-rank run whose friction angle differs by 1e-14 relative,
# or 1e-10 of each column's scale), with the same contact and failure counters.
# Two blocks thrown at each other (each on its own ranks: every pair across the
# partition) on 2, 3 and 4 ranks; the fragmenting plate; a platen curve with
# friction and the elastic uniaxial test's two platens (shared nodes on the
# partition boundary, tool forces summed over the ranks); the sliding joint
# (faces handed from the law to contact, handovers sent to the rank that pairs
# their nodes). And the plate stopped at 40 % and restarted on 2 ranks.
set(mpi_contact python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_contact.py $<TARGET_FILE:cfm-solver>)
foreach(ranks 2 3 4)
  add_test(NAME mpi_contact_blocks_${ranks}_ranks COMMAND ${mpi_contact}
           ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/blocks_collide.prm ${ranks}
           "Simulation/Contact friction angle [deg] = 20.0000000000002")
  list(APPEND mpi_contact_tests mpi_contact_blocks_${ranks}_ranks)
endforeach()
foreach(ranks 2 4)
  add_test(NAME mpi_contact_plate_${ranks}_ranks COMMAND ${mpi_contact}
           ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/plate_contact.prm ${ranks}
           "Simulation/Contact friction angle [deg] = 30.0000000000003")
  list(APPEND mpi_contact_tests mpi_contact_plate_${ranks}_ranks)
endforeach()
add_test(NAME mpi_contact_tool_curve_2_ranks COMMAND ${mpi_contact}
         ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tool_curve.prm 2
         "Tool platen/Friction angles by region [deg] = body: 5.00000000000005")
add_test(NAME mpi_contact_platens_2_ranks COMMAND ${mpi_contact}
         ${CMAKE_CURRENT_SOURCE_DIR}/scenes/elastic_uniaxial.prm 2 "Tool top_platen/Friction angle [deg] = 1e-12")
add_test(NAME mpi_contact_sliding_joint_2_ranks COMMAND ${mpi_contact}
         ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sliding_joint.prm 2
         "Simulation/Contact friction angle [deg] = 30.0000000000003")
add_test(NAME mpi_restart_contact_per_rank_2_ranks COMMAND ${restart_check}
         ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi/plate_contact.prm 2 120e-6 --kill
         --set "Simulation/MPI model = per rank" --set "Output/Field format = hdf5")
list(APPEND mpi_contact_tests mpi_contact_tool_curve_2_ranks mpi_contact_platens_2_ranks
     mpi_contact_sliding_joint_2_ranks mpi_restart_contact_per_rank_2_ranks)
set_tests_properties(${mpi_contact_tests} PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
add_test(NAME mpi_interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/interrupt.sh
         $<TARGET_FILE:cfm-solver> ${CMAKE_SOURCE_DIR}/prm/slit_plate.prm 2)
set_tests_properties(mpi_wave mpi_vibration mpi_interface_pull mpi_default_scene mpi_interrupt
  mpi_pmma_strip_probes PROPERTIES
  LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# On 1, 2 and 4 ranks (issue 11 items 1-2): the mesh distributed through deal.II,
# and the per-rank model against the whole one.
add_executable(verify_distributed_mesh mpi/distributed_mesh_test.cc)
target_link_libraries(verify_distributed_mesh PRIVATE cfm_distributed)
add_executable(verify_rank_model mpi/rank_model_test.cc)
target_link_libraries(verify_rank_model PRIVATE cfm_distributed cfm_laws)
# A per-rank model's solvers saved into one parallel HDF5 checkpoint continue bit
# for bit when loaded (issue 11 item 5), the file refused on another rank count;
# the energy stop's locator over the ranks finds what the whole model's does.
add_executable(verify_per_rank_solver mpi/per_rank_solver_test.cc)
target_link_libraries(verify_per_rank_solver PRIVATE cfm_distributed cfm_laws)
foreach(ranks 2 4)
  add_test(NAME per_rank_solver_${ranks}_ranks
           COMMAND mpirun -np ${ranks} --oversubscribe $<TARGET_FILE:verify_per_rank_solver> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(per_rank_solver_${ranks}_ranks PROPERTIES LABELS mpi PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
# A checkpoint written on 3 ranks read on 3, 2 and 1 (io::read_checkpoint's
# remap: every entity's owner's row, sums, equal and rank-0 items, refusals).
add_executable(verify_checkpoint_remap mpi/checkpoint_remap_test.cc)
target_link_libraries(verify_checkpoint_remap PRIVATE cfm_core)
add_test(NAME checkpoint_remap_3_ranks
         COMMAND mpirun -np 3 --oversubscribe $<TARGET_FILE:verify_checkpoint_remap> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(checkpoint_remap_3_ranks PROPERTIES LABELS mpi PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
foreach(check distributed_mesh rank_model)
  foreach(ranks 1 2 4)
    add_test(NAME ${check}_${ranks}_ranks
             COMMAND mpirun -np ${ranks} --oversubscribe $<TARGET_FILE:verify_${check}>)
    set_tests_properties(${check}_${ranks}_ranks PROPERTIES LABELS mpi PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endforeach()
