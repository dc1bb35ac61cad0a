# Tests and benchmark of the contact module (docs/model.md section 4; docs/contact.md).
shearagg_add_test(test_contact
  SOURCES test_params.cpp test_pair_laws.cpp test_hysteresis.cpp test_springs.cpp test_jacobian.cpp
  DEPS shearagg_contact
  LABELS "unit;contact")
shearagg_add_bench(bench_contact SOURCES bench_contact.cpp DEPS shearagg_contact)
