# Sanitizer builds (docs/reliability.md): configure a separate build folder with
#   -DSG_SANITIZE=address,undefined   AddressSanitizer + UndefinedBehaviorSanitizer (make test-sanitize)
#   -DSG_SANITIZE=thread              ThreadSanitizer (make test-tsan: the multi-threaded experiments)
# Every finding aborts the test that triggers it (-fno-sanitize-recover=all), so a clean ctest run
# means no finding. Included before any target is defined, so that every module, test and the CLI
# are instrumented alike.
set(SG_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")
if(SG_SANITIZE)
  if(SG_SANITIZE MATCHES "thread" AND SG_SANITIZE MATCHES "address")
    message(FATAL_ERROR "SG_SANITIZE: ThreadSanitizer cannot be combined with AddressSanitizer")
  endif()
  set(sg_sanitize_flags -fsanitize=${SG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${sg_sanitize_flags})
  add_link_options(${sg_sanitize_flags})
  message(STATUS "stereoguide: sanitizers ${SG_SANITIZE}")
endif()
