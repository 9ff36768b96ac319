# Cross-compiling for the guide dog's aarch64 single-board computer (Debian 12 arm64) with Debian's
# g++-aarch64-linux-gnu. The arm64 libraries come from the sysroot that toolchain/aarch64_sysroot.sh
# unpacks (GUIDEDOG_SYSROOT, default build/aarch64-sysroot); the C library from the cross compiler's own
# /usr/aarch64-linux-gnu. Tests run under qemu-aarch64-static (binfmt_misc is not needed).
#   toolchain/aarch64_sysroot.sh && cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
if(NOT GUIDEDOG_SYSROOT)
  get_filename_component(GUIDEDOG_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build/aarch64-sysroot" ABSOLUTE)
endif()
set(GUIDEDOG_SYSROOT "${GUIDEDOG_SYSROOT}" CACHE PATH "arm64 packages unpacked by toolchain/aarch64_sysroot.sh")
if(NOT EXISTS "${GUIDEDOG_SYSROOT}/.packages")
  message(FATAL_ERROR "no aarch64 sysroot in ${GUIDEDOG_SYSROOT}: run toolchain/aarch64_sysroot.sh first")
endif()
set(CMAKE_FIND_ROOT_PATH "${GUIDEDOG_SYSROOT}" /usr/aarch64-linux-gnu)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Where the unpacked libraries are: besides the multiarch directories, BLAS and LAPACK sit in their
# alternatives' directories (no update-alternatives ran) and HDF4 and OGDI (under GDAL) in /usr/lib.
set(_gd_libdirs "")
set(CMAKE_EXE_LINKER_FLAGS_INIT "")
foreach(_d usr/lib/aarch64-linux-gnu lib/aarch64-linux-gnu usr/lib/aarch64-linux-gnu/blas usr/lib/aarch64-linux-gnu/lapack usr/lib)
  string(APPEND _gd_libdirs "${GUIDEDOG_SYSROOT}/${_d}:")
  # The libraries' own dependencies (GDAL under imgcodecs, ...) are found through rpath-link at link time.
  string(APPEND CMAKE_EXE_LINKER_FLAGS_INIT " -Wl,-rpath-link,${GUIDEDOG_SYSROOT}/${_d}")
endforeach()
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${CMAKE_EXE_LINKER_FLAGS_INIT}")
# The multiarch include directory (jconfig.h of libjpeg, ...), searched after the compiler's own, as a
# native build has /usr/include/x86_64-linux-gnu.
set(CMAKE_C_FLAGS_INIT "-idirafter ${GUIDEDOG_SYSROOT}/usr/include/aarch64-linux-gnu")
set(CMAKE_CXX_FLAGS_INIT "-idirafter ${GUIDEDOG_SYSROOT}/usr/include/aarch64-linux-gnu")
set(ENV{PKG_CONFIG_LIBDIR} "${GUIDEDOG_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${GUIDEDOG_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${GUIDEDOG_SYSROOT}")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /usr/aarch64-linux-gnu -E "LD_LIBRARY_PATH=${_gd_libdirs}")
# The real dog: the linux board is linked into guidedog.
set(GUIDEDOG_BOARD linux CACHE STRING "" FORCE)
