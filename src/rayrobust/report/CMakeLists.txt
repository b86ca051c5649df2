# The report: results.json -> one document of sections (report_doc), rendered to
# Markdown and HTML (report_md), and the recommendations. Reads only results files, so
# it depends on the verifier for the results' types and schema, never the reverse.
add_library(rayrobust_report STATIC report_doc.cpp report_md.cpp recommend.cpp mutation.cpp)
target_link_libraries(rayrobust_report PUBLIC rayrobust_verify PRIVATE rayrobust::warnings)
