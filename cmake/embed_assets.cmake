# Writes OUT, a C++ file defining NAMESPACE::page_assets() (declared in HEADER): each file of
# FILES (a page's HTML, CSS and JavaScript) as bytes, by its name, so the program serves them
# itself and loads nothing from disk. Used by the operator page and the pilot's screen.
# Run as: cmake -DOUT=... -DFILES=a,b -DHEADER=dir/page_assets.h -DNAMESPACE=conav::x -P embed_assets.cmake
string(REPLACE "," ";" FILES "${FILES}")
set(body "#include \"${HEADER}\"\n\nnamespace ${NAMESPACE} {\nnamespace {\n")
set(table "")
set(i 0)
foreach(f IN LISTS FILES)
  file(READ "${f}" hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
  get_filename_component(name "${f}" NAME)
  string(LENGTH "${hex}" n)
  math(EXPR n "${n} / 2")
  string(APPEND body "const char kAsset${i}[] = {${bytes} 0};\n")
  string(APPEND table "      {\"/${name}\", std::string_view(kAsset${i}, ${n})},\n")
  math(EXPR i "${i} + 1")
endforeach()
string(APPEND body "}  // namespace\n\nconst std::map<std::string, std::string_view>& page_assets() {\n"
       "  static const std::map<std::string, std::string_view> assets{\n${table}  };\n"
       "  return assets;\n}\n\n}  // namespace ${NAMESPACE}\n")
file(WRITE "${OUT}.tmp" "${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
