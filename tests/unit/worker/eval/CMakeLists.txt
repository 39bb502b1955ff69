mg_add_test(eval_evaluate_test SOURCES evaluate_test.cc DEPS mg_worker_eval LABELS unit)
mg_add_test(eval_exploits_test SOURCES exploits_test.cc DEPS mg_worker_eval LABELS unit)
mg_add_test(eval_task_fitness_test SOURCES task_fitness_test.cc DEPS mg_worker_eval LABELS unit)
mg_add_test(eval_guards_test SOURCES guards_test.cc DEPS mg_worker_eval LABELS unit)
