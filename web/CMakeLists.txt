# web: the dashboard's and the 3-D replay viewer's assets, built into the
# binary so that `morphogrid` needs no files at run time and a replay page
# can be written as one standalone HTML file.
#
# Every web/*.js, *.html and *.css file is an asset under its file name,
# plus two libraries from Debian's packages: three.js (libjs-three) and
# Chart.js (libjs-chart.js). The bytes are included with the assembler's
# .incbin, so an asset is rebuilt when its file changes.
set(MG_THREE_JS /usr/share/javascript/three/three.min.js CACHE FILEPATH "three.js (Debian libjs-three)")
set(MG_CHART_JS /usr/share/javascript/chart.js/chart.min.js CACHE FILEPATH "Chart.js (Debian libjs-chart.js)")
foreach(lib IN ITEMS ${MG_THREE_JS} ${MG_CHART_JS})
  if(NOT EXISTS ${lib})
    message(FATAL_ERROR "${lib} not found: run deploy/local/deps.sh (libjs-three, libjs-chart.js)")
  endif()
endforeach()

file(GLOB MG_WEB_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.js ${CMAKE_CURRENT_SOURCE_DIR}/*.html ${CMAKE_CURRENT_SOURCE_DIR}/*.css)
list(SORT MG_WEB_FILES)
list(APPEND MG_WEB_FILES ${MG_THREE_JS} ${MG_CHART_JS})

set(MG_WEB_ASM "")
set(MG_WEB_TABLE "")
set(index 0)
foreach(file IN LISTS MG_WEB_FILES)
  get_filename_component(name ${file} NAME)
  string(APPEND MG_WEB_ASM
         "    \".balign 16\\n\"\n"
         "    \"mg_web_asset_${index}_begin:\\n\"\n"
         "    \".incbin \\\"${file}\\\"\\n\"\n"
         "    \"mg_web_asset_${index}_end:\\n\"\n")
  string(APPEND MG_WEB_TABLE
         "extern \"C\" const char mg_web_asset_${index}_begin[];\n"
         "extern \"C\" const char mg_web_asset_${index}_end[];\n")
  list(APPEND MG_WEB_ENTRIES
       "    {\"${name}\", mg_web_asset_${index}_begin, mg_web_asset_${index}_end},")
  math(EXPR index "${index} + 1")
endforeach()
list(JOIN MG_WEB_ENTRIES "\n" MG_WEB_ENTRIES)
configure_file(assets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/assets.cc @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/assets.cc PROPERTIES OBJECT_DEPENDS "${MG_WEB_FILES}")

mg_library(mg_web SOURCES ${CMAKE_CURRENT_BINARY_DIR}/assets.cc ${CMAKE_CURRENT_SOURCE_DIR}/xml_escape.cc)
