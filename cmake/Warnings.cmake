add_library(rayrobust_warnings INTERFACE)
add_library(rayrobust::warnings ALIAS rayrobust_warnings)
target_compile_options(rayrobust_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${RAYROBUST_WERROR}>:-Werror>)
