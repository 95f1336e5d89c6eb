# vrths_render: off-screen frames of recorded runs (OpenGL through OSMesa, PNG
# through libpng) and the study's figures (PLplot); reads runs, not Simbody.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
find_package(PNG REQUIRED)
file(GLOB VRTHS_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vrths_render STATIC ${VRTHS_RENDER_SOURCES})
find_package(Threads REQUIRED)
target_link_libraries(vrths_render PUBLIC vrths_models PRIVATE PkgConfig::OSMESA PkgConfig::PLPLOT PNG::PNG
                      Threads::Threads)
target_compile_options(vrths_render PRIVATE ${VRTHS_WARNINGS})
