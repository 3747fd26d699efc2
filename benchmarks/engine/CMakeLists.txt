bt_add_benchmark(engine_bench
  SOURCES step_bench.cpp
  LIBS bt_engine)

# Element CSV and VTK writing.
bt_add_benchmark(output_bench
  SOURCES output_bench.cpp
  LIBS bt_engine)
