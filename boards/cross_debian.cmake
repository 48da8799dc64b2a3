# Shared by the cross toolchain files: Debian multiarch layout for the triple in KESTREL_TRIPLE.
set(CMAKE_C_COMPILER "${KESTREL_TRIPLE}-gcc")
set(CMAKE_CXX_COMPILER "${KESTREL_TRIPLE}-g++")
set(CMAKE_LIBRARY_ARCHITECTURE "${KESTREL_TRIPLE}")
# Headers are shared across architectures in /usr/include; libraries live in /usr/lib/<triple>.
set(CMAKE_FIND_ROOT_PATH "/usr/${KESTREL_TRIPLE}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config must see only the target's .pc files, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${KESTREL_TRIPLE}/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")
