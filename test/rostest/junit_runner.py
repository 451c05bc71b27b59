"""Runs a rostest test node's unittest cases and writes their JUnit XML.

rostest.rosrun records a skipped test as passed and drops the reason; tests
that skip because ../shared/data is absent must say so. This writes the same
file rostest asks for (--gtest_output=xml:PATH) with <skipped> elements.
"""
import sys
import time
import unittest
import xml.etree.ElementTree as ElementTree


def _output_path(argv):
    for argument in argv:
        if argument.startswith('--gtest_output=xml:'):
            return argument[len('--gtest_output=xml:'):]
    return None


def run(test_class, suite_name):
    suite = unittest.TestLoader().loadTestsFromTestCase(test_class)
    test_ids = [test.id() for test in suite]  # the suite forgets its tests once run
    result = unittest.TextTestRunner(stream=sys.stdout, verbosity=2).run(suite)
    path = _output_path(sys.argv)
    if path:
        root = ElementTree.Element('testsuite', name=suite_name, tests=str(result.testsRun),
                                   failures=str(len(result.failures)), errors=str(len(result.errors)),
                                   skipped=str(len(result.skipped)), timestamp=time.strftime('%Y-%m-%dT%H:%M:%S'))
        outcomes = {}
        for test, text in result.failures:
            outcomes[test.id()] = ('failure', text)
        for test, text in result.errors:
            outcomes[test.id()] = ('error', text)
        for test, text in result.skipped:
            outcomes[test.id()] = ('skipped', text)
        for test_id in test_ids:
            case = ElementTree.SubElement(root, 'testcase', classname=test_class.__name__,
                                          name=test_id.split('.')[-1])
            if test_id in outcomes:
                kind, text = outcomes[test_id]
                element = ElementTree.SubElement(case, kind, message=text.strip().splitlines()[-1][:500])
                element.text = text
        ElementTree.ElementTree(root).write(path, encoding='utf-8', xml_declaration=True)
    for test, reason in result.skipped:
        print('SKIPPED %s: %s' % (test.id(), reason))
    sys.exit(0 if result.wasSuccessful() else 1)
