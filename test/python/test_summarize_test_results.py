import importlib.util
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
spec = importlib.util.spec_from_file_location('summarize', os.path.join(ROOT, 'tools', 'summarize_test_results.py'))
summarize = importlib.util.module_from_spec(spec)
spec.loader.exec_module(summarize)


def write(directory, name, text):
    path = directory / name
    path.write_text(text)
    return path


GTEST = '''<testsuites tests="3"><testsuite name="A">
<testcase name="ok"/><testcase name="bad"><failure message="x"/></testcase>
<testcase name="skip" result="skipped"><skipped/></testcase></testsuite></testsuites>'''
ROSUNIT_OK = '<testsuite tests="2"><testcase name="a"/><testcase name="b"/></testsuite>'
WRAPPER_FAILED = '<testsuite tests="1"><testcase name="testx"><failure message="died"/></testcase></testsuite>'
WRAPPER_OK = '<testsuite tests="1"><testcase name="testok"/></testsuite>'
ROSUNIT_FAILED = ('<testsuite tests="2"><testcase name="a"/>'
                  '<testcase name="b"><failure message="no"/></testcase></testsuite>')


def test_counts_each_outcome(tmp_path):
    write(tmp_path, 'gtest-core.xml', GTEST)
    _, totals = summarize.summarize(str(tmp_path))
    assert totals == [1, 1, 1]


def test_rostest_wrapper_counts_only_when_the_test_node_left_no_failure(tmp_path):
    write(tmp_path, 'rosunit-ok.xml', ROSUNIT_OK)
    write(tmp_path, 'rostest-test_rostest_ok.xml', WRAPPER_OK)
    write(tmp_path, 'rostest-test_rostest_crashed.xml', WRAPPER_FAILED)
    _, totals = summarize.summarize(str(tmp_path))
    assert totals == [2, 1, 0]


def test_a_wrapper_finds_its_test_by_test_name_not_by_file_name(tmp_path):
    # One launch file run on two event loops (ARGS): the wrapper's file is named after the launch file and its
    # arguments, the test node's after its test-name. A failure the test node recorded counts once.
    write(tmp_path, 'rosunit-faults_roscpp.xml', ROSUNIT_FAILED)
    write(tmp_path, 'rostest-faults__event_loop_roscpp.xml',
          '<testsuite tests="1"><testcase name="testfaults_roscpp"><failure message="1 failed"/></testcase>'
          '</testsuite>')
    _, totals = summarize.summarize(str(tmp_path))
    assert totals == [1, 1, 0]


def test_broken_xml_and_failed_checks_are_failures(tmp_path):
    write(tmp_path, 'pytest-x.xml', '<testsuite><testcase')
    _, totals = summarize.summarize(str(tmp_path), ['catkin_lint'])
    assert totals == [0, 2, 0]


def test_main_prints_closing_line_and_exit_status(tmp_path, capsys):
    write(tmp_path, 'rosunit-ok.xml', ROSUNIT_OK)
    assert summarize.main(['x', str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip().splitlines()[-1] == '2 passed, 0 failed, 0 skipped'
    assert summarize.main(['x', str(tmp_path / 'empty')]) == 1
