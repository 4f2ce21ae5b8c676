# report module: the output folder (staging, lock, publish), side files, streamed trajectory
# files and the overview's path.
marblebot_test(output_directory_test SOURCES output_directory_test.cpp LIBS marblebot::report)
marblebot_test(run_report_test SOURCES run_report_test.cpp
               LIBS marblebot::report marblebot::map marblebot_opencv)
