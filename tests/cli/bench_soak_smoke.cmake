# `mrmp bench soak` in short (CI smoke): a real mrmpd, 60 requests from 4
# participants over 20 s with bad ones among them, one SIGKILL and restart;
# exit 0 and the table. -DMRMP=... -DMRMPD=... -DSOURCE=<repo> -DOUT=dir
# Loopback DDS with a domain and tag of its own (docs/soak.md).
set(ENV{CYCLONEDDS_URI} "file://${SOURCE}/deploy/cyclonedds-loopback.xml")
set(ENV{MRMP_DDS_DOMAIN} 230)
set(ENV{MRMP_DDS_TAG} "cli_bench_soak_smoke")
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${MRMP} bench soak --mrmpd ${MRMPD} --examples ${SOURCE}/examples
                        --requests 60 --participants 4 --duration 20 --kills 1 --seed 1
                        --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 110)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mrmp bench soak exited ${rc}")
endif()
foreach(expected
        "requests \\(team requests \\+ robot goals\\) +60 \\("
        "good / bad +54 / 6\n"
        "answered with a final status +60\n"
        "bad requests with their code +6 / 6\n"
        "kills \\(SIGKILL\\) performed +1 of 1\n"
        "latency all, median / p95 / max \\[ms\\] +[0-9.]+ / [0-9.]+ / [0-9.]+\n"
        "\n +1 soak-run-1 +[0-9]+ .* SIGKILL \\(soak\\)\n"
        "\n +2 soak-run-2 +[0-9]+ .* SIGTERM: exit 0\n"
        "\n +1 kill +[0-9.]+ .* ok\n"
        "\\[PASS\\] every request answered with a final status"
        "\\[PASS\\] every solved plan passes the validator"
        "\\[PASS\\] bad requests got their error code"
        "\\[PASS\\] daemon RSS bounded"
        "\\[PASS\\] no roadmap lost beyond the last snapshot"
        "\nsoak: PASS\n")
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "the soak's table lacks '${expected}'")
  endif()
endforeach()
foreach(f requests.csv rss.csv kills.csv mrmpd-1.log mrmpd-2.log)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "mrmp bench soak wrote no ${f}")
  endif()
endforeach()
# requests.csv: a header and one row per request.
file(STRINGS ${OUT}/requests.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 61)
  message(FATAL_ERROR "requests.csv has ${n} lines, expected a header and 60 requests")
endif()
