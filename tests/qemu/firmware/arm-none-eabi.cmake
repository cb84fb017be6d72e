# Cross toolchain of the firmware test: GNU Arm Embedded (Debian's
# gcc-arm-none-eabi) for bare-metal Cortex-M; the cores' flags are the
# targets' own (tests/qemu/firmware/CMakeLists.txt).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
# Without a start-up file and linker script CMake's test link cannot work.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
