# tests/report/*_test.cpp are built by tests/CMakeLists.txt's glob; they also
# need the report writer.
foreach(name report_html_test svg_plot_test)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE stepsynth_report)
  endif()
endforeach()
