# pmpc_control: the 400 Hz runtime below the MPC (thesis ch. 6.6): feedback-policy execution,
# event-based contact handling (6.6.1), generalized-momentum contact observer.
if(TARGET ocs2_core AND TARGET pmpc_wbc AND TARGET pmpc_locomotion)
  pmpc_add_library(pmpc_control
    SOURCES
      src/control/policy_executor.cpp
      src/control/contact_events.cpp
      src/control/momentum_observer.cpp
      src/control/kinematic_state_estimator.cpp
      src/control/wbc_reference_builder.cpp
      src/control/loopshaped_policy_adapter.cpp
      src/control/timing_series.cpp
      src/control/locomotion_controller.cpp
    PUBLIC_LIBS ocs2_core pmpc_wbc pmpc_model pmpc_locomotion pmpc_config)

  pmpc_add_gtest(test_control
    SOURCES test/control/test_policy_executor.cpp test/control/test_contact_events.cpp
            test/control/test_wbc_reference_builder.cpp
            test/control/test_loopshaped_policy_adapter.cpp
            test/control/test_early_contact_schedule.cpp
    LIBS pmpc_control)
  # Own binary: it interposes malloc to count allocations per tick.
  pmpc_add_gtest(test_control_allocation
    SOURCES test/control/test_loopshaped_policy_adapter_allocation.cpp
    LIBS pmpc_control)
  # Simulator-data tests (tests may link pmpc_sim; the library does not).
  if(TARGET pmpc_sim)
    pmpc_add_gtest(test_control_sim
      SOURCES test/control/test_momentum_observer.cpp test/control/test_kinematic_state_estimator.cpp
              test/control/test_wbc_stance_in_simulation.cpp
      LIBS pmpc_control pmpc_sim pmpc_model)
    # The MPC walks the simulated robot (closed loop, issue 9).
    pmpc_add_gtest(test_locomotion_controller_walk
      SOURCES test/control/test_locomotion_controller_walk.cpp
      LIBS pmpc_control pmpc_sim pmpc_model)
    # The closed-loop trot on the kinematic state estimator, checked against ground truth.
    pmpc_add_gtest(test_locomotion_controller_estimator_walk
      SOURCES test/control/test_locomotion_controller_estimator_walk.cpp
      LIBS pmpc_control pmpc_sim pmpc_model)
    # Own binary: malloc counting around LocomotionController::tick() in the closed loop.
    pmpc_add_gtest(test_locomotion_controller_allocation
      SOURCES test/control/test_locomotion_controller_allocation.cpp
      LIBS pmpc_control pmpc_sim pmpc_model)
  endif()
endif()
