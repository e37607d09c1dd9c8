# Cross-build for 64-bit ARM (a Raspberry Pi 4/5, a Jetson, an arm64 control PC) on a Debian
# x86-64 machine, with Debian's cross compiler and the arm64 builds of the project's packages
# (multiarch). The `arm64` preset uses this file; tools/cross-arm64.sh installs what it needs,
# builds and runs the tests under qemu-aarch64 (docs/deployment.md, "Another CPU").
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Headers and libraries from the arm64 packages (/usr/include is shared by multiarch; the libraries
# and their CMake packages are under /usr/lib/aarch64-linux-gnu); programs (protoc) from the host.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)

# Test programs run under user-mode emulation (the arm64 loader and libraries are the multiarch ones).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
