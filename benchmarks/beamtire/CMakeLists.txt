bt_add_benchmark(bench_beamtire SOURCES beam_tyre_bench.cpp LIBS bt_beamtire bt_contact
                 OpenMP::OpenMP_CXX)
bt_add_benchmark(bench_rolling SOURCES rolling_bench.cpp LIBS bt_engine)
bt_add_benchmark(bench_soil SOURCES soil_bench.cpp LIBS bt_engine)
bt_add_benchmark(bench_elements SOURCES elements_bench.cpp LIBS bt_engine)
