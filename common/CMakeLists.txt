# libragmop: physics, models, trajectory engine, optimizer, case I/O. No DDS.
#
# One static library per layer (docs/architecture.md), each linking only the layers
# below it, with an explicit source list per folder: a new file is added to its folder's
# list; a call into a layer above fails to link, and an include of a layer above fails
# the ragmop_layering check (check_layers.cmake), which every layer library depends on.
#
#   base (core, math) <- models <- vehicle <- trajectory <- evaluation <-+
#                        models <- guidance <-/
#   base <- optimizer (sees only the Evaluator interface) <--------------+- problem
#   problem <- io <- report <- app <- study <- dispersions   ragmop_core = all of them

set(RAGMOP_CORE_SOURCES src/core/number_text.cpp src/core/thread_pool.cpp)
set(RAGMOP_MATH_SOURCES src/math/interpolation.cpp src/math/mach_alpha_table.cpp)
set(RAGMOP_MODELS_SOURCES
  src/models/aerodynamics.cpp
  src/models/atmosphere.cpp
  src/models/earth.cpp
  src/models/moment_balance.cpp
  src/models/us1962_table.cpp)
set(RAGMOP_VEHICLE_SOURCES
  src/vehicle/flyback.cpp
  src/vehicle/vehicle.cpp)
set(RAGMOP_GUIDANCE_SOURCES src/guidance/linear_tangent.cpp)
set(RAGMOP_TRAJECTORY_SOURCES
  src/trajectory/aerodynamics_model.cpp
  src/trajectory/attitude_program.cpp
  src/trajectory/cvode_integrator.cpp
  src/trajectory/detectors.cpp
  src/trajectory/dynamics.cpp
  src/trajectory/engine.cpp
  src/trajectory/flight.cpp
  src/trajectory/flight_conditions.cpp
  src/trajectory/guided_stage.cpp
  src/trajectory/iip.cpp
  src/trajectory/orbit.cpp
  src/trajectory/point.cpp
  src/trajectory/propellant_ledger.cpp
  src/trajectory/propulsion_model.cpp
  src/trajectory/record.cpp
  src/trajectory/rk4_integrator.cpp
  src/trajectory/state_vector_ops.cpp
  src/trajectory/step_maxima.cpp
  src/trajectory/target_cutoff.cpp)
set(RAGMOP_EVALUATION_SOURCES
  src/evaluation/functions.cpp
  src/evaluation/orbit_summary.cpp
  src/evaluation/payload.cpp)
set(RAGMOP_OPTIMIZER_SOURCES
  src/optimizer/batch_merger.cpp
  src/optimizer/batch_runner.cpp
  src/optimizer/broyden.cpp
  src/optimizer/curvature_model.cpp
  src/optimizer/dense_qp.cpp
  src/optimizer/flying_start.cpp
  src/optimizer/influence.cpp
  src/optimizer/kdb.cpp
  src/optimizer/multi_start.cpp
  src/optimizer/optimize.cpp
  src/optimizer/optimality.cpp
  src/optimizer/optimizer.cpp
  src/optimizer/options.cpp
  src/optimizer/problem.cpp
  src/optimizer/qy_search.cpp
  src/optimizer/run_base.cpp
  src/optimizer/report.cpp
  src/optimizer/sqp.cpp
  src/optimizer/sqp_gradient.cpp
  src/optimizer/step_fits.cpp
  src/optimizer/thread_pool_evaluator.cpp
  src/optimizer/update_equations.cpp
  src/optimizer/weighting.cpp)
set(RAGMOP_PROBLEM_SOURCES src/problem/case_problem.cpp)
set(RAGMOP_IO_SOURCES
  src/io/case_json.cpp
  src/io/case_json_check.cpp
  src/io/case_json_errors.cpp
  src/io/case_json_guidance.cpp
  src/io/case_json_pointer.cpp
  src/io/case_json_settings.cpp
  src/io/case_optimization_limits.cpp
  src/io/inert_parameters.cpp
  src/io/exchange_files.cpp
  src/io/json_limits.cpp
  src/io/kml.cpp
  src/io/namelist.cpp
  src/io/namelist_import.cpp
  src/io/oem.cpp
  src/io/optimality_json.cpp
  src/io/pointer_case_builder.cpp
  src/io/pointer_parameters.cpp
  src/io/printout.cpp
  src/io/run_outputs.cpp
  src/io/run_summary.cpp
  src/io/run_summary_full.cpp
  src/io/schema_leaf.cpp
  src/io/summary_json.cpp
  src/io/text_file.cpp
  src/io/trajectory_csv.cpp
  src/io/utc_time.cpp
  src/io/warnings.cpp)
set(RAGMOP_REPORT_SOURCES
  src/report/boptbl.cpp
  src/report/convergence_plot.cpp
  src/report/csv_table.cpp
  src/report/gnuplot_pool.cpp
  src/report/html_report.cpp
  src/report/plot.cpp
  src/report/ground_track.cpp
  src/report/progress_display.cpp
  src/report/optimality_html.cpp
  src/report/progress_line.cpp
  src/report/run_facts.cpp
  src/report/study_progress.cpp
  src/report/study_report.cpp)
set(RAGMOP_APP_SOURCES
  src/app/local_evaluator.cpp
  src/app/case_starts.cpp
  src/app/run_case.cpp
  src/app/simulate_case.cpp)
set(RAGMOP_STUDY_SOURCES
  src/study/run_study.cpp
  src/study/shared_pool.cpp
  src/study/study.cpp)
set(RAGMOP_DISPERSIONS_SOURCES
  src/dispersions/dispersion_report.cpp
  src/dispersions/dispersions.cpp
  src/dispersions/flight_limits.cpp
  src/dispersions/guided_base.cpp
  src/dispersions/normal_tail.cpp
  src/dispersions/run_dispersions.cpp)

# The schemas are compiled into the library so that validation never depends on where
# the program is run from. ragmop_embed(INPUT SYMBOL OUT_VAR): a generated .cpp holding
# INPUT as ragmop::generated::SYMBOL (std::string_view); its path in OUT_VAR.
function(ragmop_embed input symbol out_var)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/generated/${symbol}.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/common/embed_text.cmake
    COMMENT "Embedding ${input}")
  set(${out_var} ${output} PARENT_SCOPE)
endfunction()
ragmop_embed(${PROJECT_SOURCE_DIR}/configs/schema/case.schema.json case_schema_text RAGMOP_SCHEMA_CPP)
ragmop_embed(${PROJECT_SOURCE_DIR}/configs/schema/study.schema.json study_schema_text RAGMOP_STUDY_SCHEMA_CPP)
ragmop_embed(${PROJECT_SOURCE_DIR}/configs/schema/dispersions.schema.json dispersions_schema_text
  RAGMOP_DISPERSIONS_SCHEMA_CPP)

# The include rule of the layers, checked on every build (and by ctest -R layering).
file(GLOB_RECURSE RAGMOP_LAYERED_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/include/ragmop/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
set(RAGMOP_LAYERING_STAMP ${CMAKE_CURRENT_BINARY_DIR}/layering.stamp)
add_custom_command(
  OUTPUT ${RAGMOP_LAYERING_STAMP}
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${RAGMOP_LAYERING_STAMP}
  DEPENDS ${RAGMOP_LAYERED_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake
  COMMENT "Checking the layering of common/")
add_custom_target(ragmop_layering DEPENDS ${RAGMOP_LAYERING_STAMP})

# ragmop_layer(NAME SOURCES... [PUBLIC deps...] [PRIVATE deps...])
function(ragmop_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_link_libraries(${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  add_dependencies(${name} ragmop_layering)
endfunction()

ragmop_layer(ragmop_base SOURCES ${RAGMOP_CORE_SOURCES} ${RAGMOP_MATH_SOURCES}
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
target_include_directories(ragmop_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
ragmop_layer(ragmop_models SOURCES ${RAGMOP_MODELS_SOURCES} PUBLIC ragmop_base)
ragmop_layer(ragmop_vehicle SOURCES ${RAGMOP_VEHICLE_SOURCES} PUBLIC ragmop_models)
ragmop_layer(ragmop_guidance SOURCES ${RAGMOP_GUIDANCE_SOURCES} PUBLIC ragmop_models)
ragmop_layer(ragmop_trajectory SOURCES ${RAGMOP_TRAJECTORY_SOURCES} PUBLIC ragmop_vehicle ragmop_guidance
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared)
ragmop_layer(ragmop_evaluation SOURCES ${RAGMOP_EVALUATION_SOURCES} PUBLIC ragmop_trajectory)
ragmop_layer(ragmop_optimizer SOURCES ${RAGMOP_OPTIMIZER_SOURCES} PUBLIC ragmop_base)
ragmop_layer(ragmop_problem SOURCES ${RAGMOP_PROBLEM_SOURCES} PUBLIC ragmop_evaluation ragmop_optimizer)
ragmop_layer(ragmop_io SOURCES ${RAGMOP_IO_SOURCES} ${RAGMOP_SCHEMA_CPP} PUBLIC ragmop_problem PRIVATE valijson)
ragmop_layer(ragmop_report SOURCES ${RAGMOP_REPORT_SOURCES} PUBLIC ragmop_io)
ragmop_layer(ragmop_app SOURCES ${RAGMOP_APP_SOURCES} PUBLIC ragmop_report)
ragmop_layer(ragmop_study SOURCES ${RAGMOP_STUDY_SOURCES} ${RAGMOP_STUDY_SCHEMA_CPP} PUBLIC ragmop_app
  PRIVATE valijson)
# Monte Carlo dispersions: above study/, whose SharedPool flies the samples.
ragmop_layer(ragmop_dispersions SOURCES ${RAGMOP_DISPERSIONS_SOURCES} ${RAGMOP_DISPERSIONS_SCHEMA_CPP}
  PUBLIC ragmop_study PRIVATE valijson)
target_include_directories(ragmop_dispersions SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})

# What the services, tests and benchmarks link: every layer.
add_library(ragmop_core INTERFACE)
target_link_libraries(ragmop_core INTERFACE ragmop_dispersions)
