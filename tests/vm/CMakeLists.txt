# The real-driver tier: the linux board's guidedog in a QEMU VM against vivid, gpio-sim and a guest UART
# joined to the simulated Pioneer (vm_run.sh). Once as it is, and once with each of the three broken, to show
# that the test notices. Needs tests/vm/vm_prepare.sh (toolchain/test.sh runs it); skips (77) without it.
# Not in the sanitizer build: the guest runs the Release binary without ASan's runtime.
if(NOT GUIDEDOG_SANITIZE AND TARGET guidedog_linux_board)
  foreach(case real_drivers break_camera break_gpio break_uart)
    set(extra "")
    if(case MATCHES "^break_(.*)$")
      set(extra --break ${CMAKE_MATCH_1})
    endif()
    add_test(NAME vm.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vm_run.sh --firmware $<TARGET_FILE:guidedog_linux_board>
                     --sim $<TARGET_FILE:guidedog> --out ${CMAKE_CURRENT_BINARY_DIR}/${case} ${extra})
    set_tests_properties(vm.${case} PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
  # The stretch: Debian with systemd in the VM, flash.sh --root installing, the unit starting it at boot.
  add_test(NAME vm.systemd_boot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vm_systemd.sh --firmware $<TARGET_FILE:guidedog_linux_board>
                   --sim $<TARGET_FILE:guidedog> --out ${CMAKE_CURRENT_BINARY_DIR}/systemd_boot)
  set_tests_properties(vm.systemd_boot PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
