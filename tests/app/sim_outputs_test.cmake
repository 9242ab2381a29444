# `ddmr sim --csv --summary-json` and `ddmr path --csv` write what docs/cli.md promises.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

execute_process(COMMAND ${DDMR} sim --config ${SRC}/config/paper.yaml --rate-hz 100
                        --csv ${WORK}/run.csv --summary-json ${WORK}/summary.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ddmr sim failed: ${rc}")
endif()
foreach(line "max position error" "max heading error" "max contour error" "peak wheel speed"
             "path length" "duration")
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary lacks '${line}':\n${out}")
  endif()
endforeach()

file(READ ${WORK}/summary.json json)
foreach(key e_max_m e_rms_m heading_err_max_rad contour_err_max_m wheel_speed_max_rad_s
            path_length_m duration_s)
  string(JSON value ERROR_VARIABLE err GET "${json}" ${key})
  if(err OR value STREQUAL "")
    message(FATAL_ERROR "summary.json lacks ${key}: ${err}")
  endif()
endforeach()

file(STRINGS ${WORK}/run.csv rows)
list(LENGTH rows n)
list(GET rows 0 header)
string(JSON duration GET "${json}" duration_s)
if(n LESS 6000)
  message(FATAL_ERROR "run.csv has ${n} rows for a ${duration} s run at 100 Hz")
endif()
foreach(col t x_ref y_ref theta_ref v_ref omega_ref x y theta e_x e_y e_theta e kp ki kd v omega
            wheel_left_cmd wheel_right_cmd)
  string(REGEX MATCH "(^|,)${col}(,|$)" found "${header}")
  if(NOT found)
    message(FATAL_ERROR "run.csv header lacks ${col}: ${header}")
  endif()
endforeach()

execute_process(COMMAND ${DDMR} path --config ${SRC}/config/paper.yaml --csv ${WORK}/path.csv
                RESULT_VARIABLE rc OUTPUT_QUIET)
file(STRINGS ${WORK}/path.csv path_rows)
list(GET path_rows 0 path_header)
if(NOT rc EQUAL 0 OR NOT path_header STREQUAL "t,x,y,theta,v,omega,kappa,s")
  message(FATAL_ERROR "ddmr path: rc ${rc}, header ${path_header}")
endif()
