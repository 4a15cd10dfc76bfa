# Warnings are errors for our own code; third-party headers are included as SYSTEM.
add_library(softdrone_warnings INTERFACE)
target_compile_options(softdrone_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wconversion -Wno-sign-conversion -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Werror
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC PR 105651).
  -Wno-restrict
  # Aggregates with defaulted members are initialised partially on purpose.
  -Wno-missing-field-initializers)

add_library(softdrone_sanitize INTERFACE)
if(SOFTDRONE_SANITIZE)
  target_compile_options(softdrone_sanitize INTERFACE -fsanitize=address,undefined
                                                      -fno-omit-frame-pointer -fno-sanitize-recover=all
                                                      # The sanitizers' instrumentation makes GCC 12
                                                      # report false maybe-uninitialized warnings in
                                                      # CGAL and libstdc++ headers (see GCC's manual).
                                                      -Wno-maybe-uninitialized)
  target_link_options(softdrone_sanitize INTERFACE -fsanitize=address,undefined)
endif()
