# Writes OUT: the report's style sheet (CSS) and script (JS) as C++ string constants
# (reports/html.cpp: kReportCss, kReportJs).
file(READ "${CSS}" css)
file(READ "${JS}" js)
file(WRITE "${OUT}" "// Generated from reports/assets/ by reports/embed_assets.cmake.\nnamespace rasterproof::reports {\nextern const char kReportCss[] = R\"RPASSET(${css})RPASSET\";\nextern const char kReportJs[] = R\"RPASSET(${js})RPASSET\";\n}\n")
