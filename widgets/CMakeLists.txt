# widgets: the drawing components of the GUI (plots, phase diagram, editors). Qt Widgets,
# Charts and Svg on top of core; they know nothing of devices or sessions.
file(GLOB_RECURSE SMA_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(smawidgets STATIC ${SMA_WIDGETS_SOURCES})
# Includes are spelled with the folder ("widgets/plot/sample_table.h"); the include
# root holds widgets/ only.
sma_include_root(smawidgets PUBLIC widgets)
target_link_libraries(smawidgets PUBLIC smacore Qt6::Widgets Qt6::Charts Qt6::Svg PRIVATE sma_warnings)
set_target_properties(smawidgets PROPERTIES POSITION_INDEPENDENT_CODE ON)
