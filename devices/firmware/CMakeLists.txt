# The Arduino Uno DAQ firmware (sma_daq/), cross-compiled with Debian's gcc-avr
# against the Arduino core sources of arduino-core-avr, without the Arduino IDE.
# Optional: on by default only when the toolchain and the core are installed.
find_program(SMA_AVR_GCC avr-gcc)
find_program(SMA_AVR_GXX avr-g++)
find_program(SMA_AVR_AR avr-ar)
find_program(SMA_AVR_OBJCOPY avr-objcopy)
find_program(SMA_AVR_SIZE avr-size)
set(SMA_ARDUINO_AVR_DIR /usr/share/arduino/hardware/arduino/avr CACHE PATH "Arduino AVR core (arduino-core-avr)")
set(SMA_FW_TOOLS_FOUND OFF)
if(SMA_AVR_GCC AND SMA_AVR_GXX AND SMA_AVR_AR AND SMA_AVR_OBJCOPY AND SMA_AVR_SIZE
   AND EXISTS ${SMA_ARDUINO_AVR_DIR}/cores/arduino/Arduino.h)
  set(SMA_FW_TOOLS_FOUND ON)
endif()
option(SMA_BUILD_FIRMWARE "Build the Arduino DAQ firmware (needs gcc-avr, avr-libc, arduino-core-avr)" ${SMA_FW_TOOLS_FOUND})
set(SMA_FIRMWARE_HARD_MAX_DUTY 512 CACHE STRING "Firmware hard duty limit (PWM counts of 1023)")
# The on-board EKF's constants (fw_params.h) come from this parameter set and rig file, generated
# at build time by sma_fw_paramgen (docs/decisions.md).
set(SMA_FIRMWARE_PARAMS thesis-table-3.1 CACHE STRING "Parameter set (builtin name or JSON file) of the on-board EKF")
set(SMA_FIRMWARE_RIG ${PROJECT_SOURCE_DIR}/resources/rigs/thesis-arduino.json CACHE FILEPATH
    "Rig file whose conditioning the on-board EKF uses")
# The standalone mode's program (thesis Fig. 7.7, fw_standalone.h): a builtin name or a JSON file.
set(SMA_FIRMWARE_STANDALONE_WAVEFORM thesis-full CACHE STRING "Waveform the board plays in its standalone mode")
if(NOT SMA_BUILD_FIRMWARE)
  return()
endif()
if(NOT SMA_FW_TOOLS_FOUND)
  message(FATAL_ERROR "SMA_BUILD_FIRMWARE is ON but avr-gcc/avr-g++/avr-size or the Arduino core "
                      "(${SMA_ARDUINO_AVR_DIR}) is missing: apt-get install gcc-avr avr-libc arduino-core-avr")
endif()

set(core_dir ${SMA_ARDUINO_AVR_DIR}/cores/arduino)
set(variant_dir ${SMA_ARDUINO_AVR_DIR}/variants/standard)
set(sketch_dir ${CMAKE_CURRENT_SOURCE_DIR}/sma_daq)
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(mcu_flags -mmcu=atmega328p -DF_CPU=16000000UL -DARDUINO=10819 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR
              -DSERIAL_TX_BUFFER_SIZE=128 -DSMA_HARD_MAX_DUTY=${SMA_FIRMWARE_HARD_MAX_DUTY}
              -I${core_dir} -I${variant_dir})
set(common_flags -Os -g -ffunction-sections -fdata-sections)
# The Arduino IDE's own flags (platform.txt); the core is not warning-clean, ours is.
set(core_c_flags ${common_flags} -w -std=gnu11)
set(core_cxx_flags ${common_flags} -w -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics
                   -DDECIMAL_DIG=__DECIMAL_DIG__)
set(sketch_flags ${common_flags} -Wall -Wextra -std=gnu++11 -fno-exceptions -fno-threadsafe-statics)

function(sma_avr_compile src obj compiler)
  add_custom_command(OUTPUT ${obj}
    COMMAND ${compiler} -c ${ARGN} ${mcu_flags} ${src} -o ${obj}
    DEPENDS ${src} ${sketch_dir}/fw_config.h
    COMMENT "avr: ${src}" VERBATIM)
endfunction()

file(GLOB core_c ${core_dir}/*.c)
file(GLOB core_cpp ${core_dir}/*.cpp)
file(GLOB core_asm ${core_dir}/*.S)
set(core_objs)
foreach(src ${core_c})
  get_filename_component(n ${src} NAME)
  sma_avr_compile(${src} ${out}/core/${n}.o ${SMA_AVR_GCC} ${core_c_flags})
  list(APPEND core_objs ${out}/core/${n}.o)
endforeach()
foreach(src ${core_cpp})
  get_filename_component(n ${src} NAME)
  sma_avr_compile(${src} ${out}/core/${n}.o ${SMA_AVR_GXX} ${core_cxx_flags})
  list(APPEND core_objs ${out}/core/${n}.o)
endforeach()
foreach(src ${core_asm})
  get_filename_component(n ${src} NAME)
  sma_avr_compile(${src} ${out}/core/${n}.o ${SMA_AVR_GCC} -x assembler-with-cpp)
  list(APPEND core_objs ${out}/core/${n}.o)
endforeach()
file(MAKE_DIRECTORY ${out}/core ${out}/sketch)
add_custom_command(OUTPUT ${out}/libarduino_core.a
  COMMAND ${CMAKE_COMMAND} -E rm -f ${out}/libarduino_core.a
  COMMAND ${SMA_AVR_AR} rcs ${out}/libarduino_core.a ${core_objs}
  DEPENDS ${core_objs} COMMENT "avr: Arduino core library" VERBATIM)

# fw_params.h: the host's parameter set as the firmware's constants.
add_executable(sma_fw_paramgen params_gen/fw_params_gen.cpp)
target_link_libraries(sma_fw_paramgen PRIVATE smadevices smacore sma_warnings)
set(gen_dir ${out}/gen)
file(MAKE_DIRECTORY ${gen_dir})
set(params_dep)
if(EXISTS ${SMA_FIRMWARE_PARAMS})
  set(params_dep ${SMA_FIRMWARE_PARAMS})
endif()
if(EXISTS ${SMA_FIRMWARE_STANDALONE_WAVEFORM})
  list(APPEND params_dep ${SMA_FIRMWARE_STANDALONE_WAVEFORM})
endif()
add_custom_command(OUTPUT ${gen_dir}/fw_params.h ${gen_dir}/fw_standalone_wave.h
  COMMAND sma_fw_paramgen ${SMA_FIRMWARE_PARAMS} ${SMA_FIRMWARE_RIG} ${gen_dir}/fw_params.h
          ${SMA_FIRMWARE_STANDALONE_WAVEFORM} ${gen_dir}/fw_standalone_wave.h
  DEPENDS sma_fw_paramgen ${SMA_FIRMWARE_RIG} ${params_dep}
  COMMENT "avr: on-board EKF constants from ${SMA_FIRMWARE_PARAMS}" VERBATIM)

file(GLOB sketch_cpp ${sketch_dir}/*.cpp)
file(GLOB sketch_headers ${sketch_dir}/*.h)
set(sketch_objs)
foreach(src ${sketch_cpp} ${sketch_dir}/sma_daq.ino)
  get_filename_component(n ${src} NAME)
  # The EKF's functions save many registers: shared prologues/epilogues keep it inside 30 KB of flash
  # (with --relax at the link, 31042 -> 29564 bytes; docs/decisions.md 46), and the other sketch
  # files' since decision 53 (~560 bytes), but for the sampler's (its ISRs' calls; it gains
  # nothing). -mstrict-X (X only as a pointer register, no offset addressing emulated on it):
  # ~460 bytes less, to fit fw_fastfloat.S (decision 55).
  # -fno-gcse -fno-split-wide-types -fno-move-loop-invariants -fno-jump-tables: avr-gcc's global CSE
  # and loop-invariant motion keep float constants and addresses live in registers across the many
  # float calls, which then spill; without them (and without wide-type splitting and jump tables)
  # the firmware is 596 bytes smaller at the same cycles (docs/decisions.md 75).
  set(extra_flags)
  if(n MATCHES "^fw_(ekf|onboard|standalone|link|output)|^sma_daq")
    set(extra_flags -mcall-prologues -mstrict-X -fno-gcse -fno-split-wide-types -fno-move-loop-invariants
                    -fno-jump-tables -fno-tree-dominator-opts -fno-tree-pre)
  endif()
  # The wire model: its small functions called, not copied into each caller (42 bytes less; the
  # step's cycles the same within a run's spread, docs/decisions.md 60).
  if(n STREQUAL "fw_ekf_model.cpp")
    list(APPEND extra_flags -fno-inline-small-functions)
  endif()
  add_custom_command(OUTPUT ${out}/sketch/${n}.o
    COMMAND ${SMA_AVR_GXX} -c ${sketch_flags} ${extra_flags} ${mcu_flags} -I${gen_dir} -x c++ ${src} -o ${out}/sketch/${n}.o
    DEPENDS ${src} ${sketch_headers} ${gen_dir}/fw_params.h ${gen_dir}/fw_standalone_wave.h COMMENT "avr: ${n}" VERBATIM)
  list(APPEND sketch_objs ${out}/sketch/${n}.o)
endforeach()

# The float multiply, add and subtract of the whole firmware: fw_fastfloat.S first, avr-libc's for
# what it hands back (the same results bit for bit; docs/decisions.md 55).
set(fastfloat_src ${sketch_dir}/fw_fastfloat.S)
set(fastfloat_obj ${out}/sketch/fw_fastfloat.S.o)
sma_avr_compile(${fastfloat_src} ${fastfloat_obj} ${SMA_AVR_GCC} -x assembler-with-cpp)
list(APPEND sketch_objs ${fastfloat_obj})
set(fastfloat_wrap -Wl,--wrap=__mulsf3 -Wl,--wrap=__addsf3 -Wl,--wrap=__subsf3)

set_property(GLOBAL PROPERTY SMA_FIRMWARE_ELF ${out}/sma_daq.elf)
add_custom_command(OUTPUT ${out}/sma_daq.elf ${out}/sma_daq.hex
  COMMAND ${SMA_AVR_GCC} -Os -Wl,--gc-sections -Wl,--relax ${fastfloat_wrap} -mmcu=atmega328p ${sketch_objs}
          ${out}/libarduino_core.a -lm -o ${out}/sma_daq.elf
  COMMAND ${SMA_AVR_OBJCOPY} -O ihex -R .eeprom ${out}/sma_daq.elf ${out}/sma_daq.hex
  COMMAND ${SMA_AVR_SIZE} -C --mcu=atmega328p ${out}/sma_daq.elf
  DEPENDS ${sketch_objs} ${out}/libarduino_core.a
  COMMENT "avr: linking sma_daq.elf (flash/RAM use below)" VERBATIM)
add_custom_target(sma_firmware ALL DEPENDS ${out}/sma_daq.elf ${out}/sma_daq.hex)
add_custom_target(sma_firmware_size
  COMMAND ${SMA_AVR_SIZE} -C --mcu=atmega328p ${out}/sma_daq.elf
  DEPENDS sma_firmware VERBATIM)

# fw_float_check.elf: fw_fastfloat.S against avr-libc's routines bit for bit in simavr, and their
# cycles (float_check/fw_float_check.c; tests/devices/simavr_fastfloat_test.cpp runs it).
set(float_check_src ${CMAKE_CURRENT_SOURCE_DIR}/float_check/fw_float_check.c)
add_custom_command(OUTPUT ${out}/fw_float_check.elf
  COMMAND ${SMA_AVR_GCC} -Os -std=gnu11 -Wall -Wextra -Werror -mmcu=atmega328p ${float_check_src} ${fastfloat_obj}
          -Wl,--relax ${fastfloat_wrap} -lm -o ${out}/fw_float_check.elf
  DEPENDS ${float_check_src} ${fastfloat_obj} COMMENT "avr: fw_float_check.elf" VERBATIM)
add_custom_target(sma_fw_float_check ALL DEPENDS ${out}/fw_float_check.elf)
set_property(GLOBAL PROPERTY SMA_FW_FLOAT_CHECK_ELF ${out}/fw_float_check.elf)
