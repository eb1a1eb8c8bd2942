# Writes INPUT as a C++ string constant `ragmop::generated::SYMBOL` into OUTPUT.
file(READ ${INPUT} CONTENT)
string(LENGTH "${CONTENT}" LEN)
set(CHUNKS "")
set(POS 0)
# Split into raw-string chunks below the compilers' literal length limits.
while(POS LESS LEN)
  string(SUBSTRING "${CONTENT}" ${POS} 8000 PART)
  string(APPEND CHUNKS "R\"RAGMOPEMBED(${PART})RAGMOPEMBED\"\n")
  math(EXPR POS "${POS} + 8000")
endwhile()
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#include <string_view>\nnamespace ragmop::generated {\nextern const std::string_view ${SYMBOL};\nconst std::string_view ${SYMBOL} =\n${CHUNKS};\n}\n")
