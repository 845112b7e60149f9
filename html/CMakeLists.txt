# HTML and SVG text for the pages tumblerig writes (report.html, the operator panel): escaping and
# a small plotting module. No I/O and no dependencies, so every page builder can use it.
tr_library(tr_html)
