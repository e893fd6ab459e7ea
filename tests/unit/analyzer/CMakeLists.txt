# Unit tests of platoon::analyzer (the MJLS engine) and of the analyzer CLI.
platoon_unit_test(analyzer_tests
  SOURCES
    test_markov_chain.cpp
    test_link_chain.cpp
    test_second_moment.cpp
    test_platoon_model.cpp
    test_drop_variant.cpp
    test_epsilon_sweep.cpp
    test_case_file.cpp
    test_commands.cpp
    test_gain_design.cpp
  LIBS platoon::analyzer)

# estimate-tpm, metrics and validate: run files and the emulator's core.
platoon_unit_test(analyzer_run_tests SOURCES test_run_analysis.cpp test_figures.cpp
  test_scenario_stability.cpp test_design.cpp
  LIBS platoon::analyzer_runs)
platoon_unit_test(analyzer_live_view_tests SOURCES test_live_view.cpp LIBS platoon::analyzer_live)

# The literal dense reference for the paper's N = 5 platoon: S is 4096 x 4096.
# Its eigenvalues come from LAPACK's dgeev in OpenBLAS (libopenblas-dev): tens
# of seconds where Eigen's own dense solver took over 10 minutes of the suite.
set(BLA_VENDOR OpenBLAS)
find_package(LAPACK REQUIRED)
add_executable(analyzer_slow_tests test_slow_dense.cpp)
target_link_libraries(analyzer_slow_tests PRIVATE platoon::analyzer LAPACK::LAPACK GTest::gtest_main
                      platoon::warnings)
add_test(NAME analyzer_slow_tests.dense_n5 COMMAND analyzer_slow_tests)
set_tests_properties(analyzer_slow_tests.dense_n5 PROPERTIES LABELS slow TIMEOUT 1200
                     ENVIRONMENT "OPENBLAS_NUM_THREADS=2")

# CLI: exit codes and messages. Regexes are joined with "@@"; they must not
# contain square brackets (CMake does not split lists inside them).
set(data "${CMAKE_CURRENT_SOURCE_DIR}/data")
function(analyzer_cli_test name args code regex)
  add_test(NAME analyzer_cli.${name}
           COMMAND ${CMAKE_COMMAND} -DANALYZER=$<TARGET_FILE:analyzer> "-DARGS=${args}"
                   -DEXPECT_CODE=${code} "-DEXPECT_REGEX=${regex}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
  set_tests_properties(analyzer_cli.${name} PROPERTIES LABELS unit)
endfunction()

analyzer_cli_test(row_sum "mjls --case ${data}/bad_row_sum.json" 2
  "bad_row_sum.json: P\\[2\\]: row sums to 0.9, must be 1 within 1e-09")
analyzer_cli_test(non_square "mjls --case ${data}/non_square.json" 2
  "non_square.json: A\\[1\\]: 2x3, must be square")
analyzer_cli_test(wrong_size "mjls --case ${data}/wrong_size.json" 2
  "wrong_size.json: P: 3x3, must be 2x2")
analyzer_cli_test(nan "mjls --case ${data}/nan.json" 2 "nan.json: invalid JSON")
analyzer_cli_test(bad_link "drop-variant --case ${data}/bad_link.json" 2
  "bad_link.json: links\\[0\\]: p_dd \\+ p_du = 0.9, must be 1")
analyzer_cli_test(missing_file "mjls --case ${data}/does_not_exist.json" 2 "does_not_exist.json: cannot open file")
analyzer_cli_test(bad_option "mjls --case ${data}/generic.json --method fastest" 2 "method")
analyzer_cli_test(platoon "mjls --case ${data}/platoon5.json" 0
  "\"rho_S\": 0.9025,@@\"R2\": 0\\.9@@\"stable\": true@@\"method\": \"triangular\\+@@\"certificate\"@@\"pi\": .@@\"modes\": 64,")
analyzer_cli_test(platoon_pruned "mjls --case ${data}/platoon9_distinct.json" 0
  "\"rho_S\": 0.9025,@@\"certified\": true@@\"method\": \"triangular\\+single-mode/dense/krylov \\(dominated\\)\"@@\"dominated\": true")
analyzer_cli_test(platoon_every_block "mjls --case ${data}/platoon9_distinct.json --every-block" 0
  "\"rho_S\": 0.9025,@@\"certified\": true@@\"method\": \"triangular\\+single-mode/dense/krylov\"")
analyzer_cli_test(generic "mjls --case ${data}/generic.json" 0
  "\"rho_S\": 1\\.0681@@\"stable\": false@@\"method\": \"dense\"@@\"pi\": .")
analyzer_cli_test(drop_variant "drop-variant --case ${data}/fast_switching.json" 0
  "\"n0\": [2-9]@@\"proposition_applies\": true@@\"slowdown_vs_bernoulli\": [0-9]")
analyzer_cli_test(epsilon_sweep "epsilon-sweep --steps 21" 0
  "eps,rho_markov,r2@@crossing: eps = 0\\.56")
analyzer_cli_test(epsilon_sweep_csv "epsilon-sweep --steps 11 --out sweep.csv" 0 "\"crossings\"@@\"epsilon\": 0\\.56")
analyzer_cli_test(epsilon_bad_link "epsilon-sweep --link 0.5 0.6 0.5 0.5" 2 "--link")

# `analyzer stability SCENARIO` (core's scenario loader and profiles).
analyzer_cli_test(stability "stability ${PROJECT_SOURCE_DIR}/scenarios/best.textproto" 0
  "\"channel\": \"ipg_markov\"@@\"ipg_chain\": \"gilbert\"@@\"rho_S\": 0.9025,@@\"stable\": true")
analyzer_cli_test(stability_sweep
  "stability ${PROJECT_SOURCE_DIR}/scenarios/worst.textproto --sweep --profiles ${PROJECT_SOURCE_DIR}/profiles --kp 40 --kd 4"
  0 "\"sweep\"@@\"density\": \"high\"@@\"congestion_control\": true@@\"rho_link_driven\"")
# The overflow profiles: a scenario on one, and the sweep over profiles/overflow/.
analyzer_cli_test(stability_overflow_sweep
  "stability ${PROJECT_SOURCE_DIR}/scenarios/worst-overflow.textproto --sweep --profiles ${PROJECT_SOURCE_DIR}/profiles/overflow"
  0 "\"name\": \"worst-overflow\"@@\"up_probability\": 0\\.0034@@\"sweep\"@@\"congestion_control\": true")
analyzer_cli_test(stability_bad_scenario "stability ${data}/bad_scenario.textproto" 2
  "bad_scenario.textproto: channel.iid.loss_probability: must be a probability")

# Run files: estimate-tpm, metrics and validate refuse bad input with exit 2.
analyzer_cli_test(estimate_missing "estimate-tpm ${data}/no_such_links.csv" 2
  "no_such_links.csv")
analyzer_cli_test(estimate_bad_bin "estimate-tpm ${data}/links_small.csv --bin -5" 2
  "--bin: -5 is not a finite number > 0")
analyzer_cli_test(estimate_small "estimate-tpm ${data}/links_small.csv" 0
  "\"pairs\": 8,@@\"rows_without_data\"@@\"pooled_by_distance\"")
analyzer_cli_test(estimate_overflow
  "estimate-tpm ${data}/links_small.csv --gaps overflow --out est-overflow.textproto" 0
  "\"gaps\": \"overflow\"@@\"overflow_mean_gap_steps\"@@\"profile_file\": \"est-overflow.textproto\"")
analyzer_cli_test(estimate_bad_gaps "estimate-tpm ${data}/links_small.csv --gaps sometimes" 2
  "--gaps: sometimes not in")
analyzer_cli_test(metrics_no_run "metrics ${data}" 2 "states.csv")
analyzer_cli_test(validate_not_mjls "validate ${PROJECT_SOURCE_DIR}/scenarios/best-extrapolate.textproto" 2
  "best-extrapolate.textproto: controller.stale_policy: must be STALE_DROP")
analyzer_cli_test(figures_bad_profiles "figures --out figs --profiles ${data} --no-plot --no-progress" 2
  "low-base.textproto: cannot open")
analyzer_cli_test(nan_gain "stability ${PROJECT_SOURCE_DIR}/scenarios/best.textproto --kp nan" 2
  "--kp: nan is not a finite number")

# The generator's calibration, plotted by the analyzer against the published
# table (issue 8, item 3): profile-gen's CSV is what `figures --calibration`
# reads.
add_test(NAME analyzer_cli.figures_calibration
         COMMAND bash -c "set -e; rm -rf cal figs-cal
           '$<TARGET_FILE:profile-gen>' calibrate --out cal --seconds 1 --jobs 1 --quiet
           '$<TARGET_FILE:analyzer>' figures --out figs-cal --calibration cal/calibration.csv \
             --scenarios '${PROJECT_SOURCE_DIR}/scenarios' --profiles '${PROJECT_SOURCE_DIR}/profiles' \
             --no-progress > /dev/null
           test -s figs-cal/calibration.png
           grep -q 'calibration.png' figs-cal/index.html
           test \"$(head -1 figs-cal/calibration.csv)\" = \"$(head -1 cal/calibration.csv)\""
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(analyzer_cli.figures_calibration PROPERTIES LABELS unit TIMEOUT 300)
analyzer_cli_test(figures_bad_calibration
  "figures --out figs-bad --calibration ${data}/links_small.csv --no-plot --no-progress --scenarios ${PROJECT_SOURCE_DIR}/scenarios --profiles ${PROJECT_SOURCE_DIR}/profiles" 2
  "links_small.csv: header: not a `profile-gen calibrate` calibration.csv")

# `analyzer design` (issue 13, item 2): bad grids refused naming the option,
# and a small map of the worst case written whole (CSV, JSON, the PNGs).
analyzer_cli_test(design_bad_grid
  "design ${PROJECT_SOURCE_DIR}/scenarios/worst.textproto --kp 2:1:5 --kd 0.1:10:5 --out d" 2
  "--kp: A must be below B for 5 points, got 2:1")
analyzer_cli_test(design_bad_count
  "design ${PROJECT_SOURCE_DIR}/scenarios/worst.textproto --kp 0.1:40:5 --kd 0.1:10:x --out d" 2
  "--kd: the point count 'x' is not an integer")
analyzer_cli_test(design_generic_case "design ${data}/generic.json --kp 1:2:2 --kd 1:2:2 --out d" 2
  "generic.json: a generic MJLS has no gains to design")
add_test(NAME analyzer_cli.design
         COMMAND bash -c "set -e; rm -rf design-cli
           '$<TARGET_FILE:analyzer>' design '${PROJECT_SOURCE_DIR}/scenarios/worst.textproto' \
             --kp 0.1:40:12 --kd 0.1:10:10 --out design-cli > design-cli.txt
           grep -q 'mean-square stable (Markov): ' design-cli.txt
           grep -q 'largest margin: Kp = ' design-cli.txt
           grep -q 'radar floor' design-cli.txt
           test \"$(head -1 design-cli/design.csv | cut -d, -f1-8)\" = 'kp,kd,rho,r2,radar_floor,stable,iid_stable,disagreement'
           test \"$(wc -l < design-cli/design.csv)\" = 121
           for f in rho r2 disagreement lift; do test -s design-cli/$f.png; done
           jq -e '.grid.points == 120 and .stable_region.count > 0 and .stable_region.count < 120
                  and (.disagreement.iid_stable_markov_unstable | has(\"count\"))
                  and .largest_margin.rho_S < 1' design-cli/design.json > /dev/null"
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(analyzer_cli.design PROPERTIES LABELS unit TIMEOUT 120)
