# gnuplot-iostream is a single header (Debian libgnuplot-iostream-dev) using Boost.Iostreams.
find_path(GNUPLOT_IOSTREAM_INCLUDE_DIR gnuplot-iostream.h)
find_program(GNUPLOT_EXECUTABLE gnuplot)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(GnuplotIostream DEFAULT_MSG GNUPLOT_IOSTREAM_INCLUDE_DIR GNUPLOT_EXECUTABLE)
if(GnuplotIostream_FOUND AND NOT TARGET GnuplotIostream::GnuplotIostream)
  add_library(GnuplotIostream::GnuplotIostream INTERFACE IMPORTED)
  set_target_properties(GnuplotIostream::GnuplotIostream PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GNUPLOT_IOSTREAM_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "Boost::iostreams;Boost::filesystem;Boost::system")
endif()
