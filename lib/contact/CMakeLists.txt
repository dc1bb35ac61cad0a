# contact: colloidal interactions between primary particles (docs/model.md section 4):
# van der Waals E9, JKR with hysteresis E10-E12, population-B bond springs E13-E15,
# force-field assembly with the analytic Jacobian. docs/contact.md documents it.
shearagg_add_module(contact
  SOURCES params.cpp vdw.cpp jkr.cpp springs.cpp force_field.cpp
  DEPS shearagg_core shearagg_population)
