# Yield and SPC of the results store (issue 11 items 5-6): pure computation on typed rows
# (yield, spc), the store queries that fetch them (store_query), and their JSON and terminal forms.
tr_library(tr_quality)
target_link_libraries(tr_quality PUBLIC tr_store nlohmann_json::nlohmann_json)
