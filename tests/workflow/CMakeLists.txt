# Tests of the Snakemake workflow (tests/workflow/test_workflow.py; docs/workflow.md).
# They drive the real executables in ${PROJECT_BINARY_DIR}/tools through Snakemake and
# Debian's Python (h5py, numpy, matplotlib, yaml, jsonschema); label "no_sanitizer" keeps
# them out of the sanitizer build (they test the workflow, not the C++).
set(SHEARAGG_WF_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with h5py/numpy/matplotlib for the workflow tests")
find_program(SHEARAGG_SNAKEMAKE snakemake)
if(NOT SHEARAGG_SNAKEMAKE OR NOT EXISTS "${SHEARAGG_WF_PYTHON}")
  message(STATUS "workflow tests disabled: snakemake or ${SHEARAGG_WF_PYTHON} not found")
  return()
endif()

set(_wf_driver ${CMAKE_CURRENT_SOURCE_DIR}/test_workflow.py)
set(_wf_tools ${PROJECT_BINARY_DIR}/tools)
set(_wf_work ${CMAKE_CURRENT_BINARY_DIR}/work)

function(shearagg_workflow_test name check timeout heavy)
  set(labels "workflow;no_sanitizer")
  if(ARGN)
    set(labels "${ARGN};no_sanitizer")
  endif()
  add_test(NAME ${name}
           COMMAND ${SHEARAGG_WF_PYTHON} ${_wf_driver} ${check}
                   --source ${PROJECT_SOURCE_DIR} --bin ${_wf_tools} --work ${_wf_work})
  set_tests_properties(${name} PROPERTIES
    LABELS "${labels}"
    TIMEOUT ${timeout}
    SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  if(heavy)
    # Jobs use both cores: do not run two workflow runs at the same time.
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK shearagg_workflow_cores PROCESSORS 2)
  endif()
endfunction()

shearagg_workflow_test(workflow_dryrun dryrun 120 0)
shearagg_workflow_test(workflow_lint lint 120 0)
shearagg_workflow_test(workflow_schema schema 120 0)
# e2e: the run, its checks and the orphaned-temporaries reruns; 253 s in the full suite on the
# shared machine (load 7-10), 8 min alone at its worst: room for a busy machine
shearagg_workflow_test(workflow_e2e_ballistic e2e 900 1)
shearagg_workflow_test(workflow_e2e_dem e2e-dem 3600 1)
shearagg_workflow_test(workflow_resume resume 300 1)
shearagg_workflow_test(workflow_variants variants 400 1)
shearagg_workflow_test(workflow_chain_end chain-end 400 1)
# chain_state.py on a chain made by hand: the checkpoint of a segment stopped in its first event
shearagg_workflow_test(workflow_chain_state chain-state 120 0)
# A run committed to a scratch git repository and continued from a fresh clone (test_workflow.py
# clone; the mechanism of results/reference, docs/workflow.md "Committed runs").
shearagg_workflow_test(workflow_clone clone 300 1)
# The SLURM profile on a one-node SLURM started by the test (tools/slurm-local.sh: root,
# slurm-wlm and munge from tools/setup-debian.sh slurm); its own label (ctest -L slurm).
shearagg_workflow_test(workflow_slurm slurm 1800 1 slurm)
