bt_add_benchmark(bench_beamtire SOURCES beam_tyre_bench.cpp LIBS bt_beamtire bt_contact)
bt_add_benchmark(bench_rolling SOURCES rolling_bench.cpp LIBS bt_engine)
bt_add_benchmark(bench_soil SOURCES soil_bench.cpp LIBS bt_engine)
