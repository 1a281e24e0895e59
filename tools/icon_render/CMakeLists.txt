# icon_render: the PNG sizes of the desktop icon from resources/desktop/smasense.svg (build time).
add_executable(icon_render ${CMAKE_CURRENT_SOURCE_DIR}/icon_render.cpp)
target_link_libraries(icon_render PRIVATE Qt6::Gui Qt6::Svg sma_warnings)
