# Cross toolchain for aarch64 from Debian's crossbuild-essential-arm64, with multiarch libraries
# (libccd-dev:arm64, libgtest-dev:arm64, libbenchmark-dev:arm64) under /usr/lib/aarch64-linux-gnu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(KESTREL_TRIPLE aarch64-linux-gnu)
include("${CMAKE_CURRENT_LIST_DIR}/../cross_debian.cmake")
