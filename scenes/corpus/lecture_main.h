/* The lecture's main.c, which its slides do not show: what its examples (lecture_light.c,
 * lecture_movelight.c, lecture_material.c, lecture_colormaterial.c) call display_model(),
 * init_model() and keyboard_model() from. Written for fixedlight from what the slides say of it
 * ("Not needed, already in main.c": glClearColor(0, 0, 0, 0) and glShadeModel(GL_SMOOTH);
 * "Already there": glEnable(GL_DEPTH_TEST); "Removed, in display() already": glClear), so that
 * each example compiles as the slides give it: a double-buffered 128 x 128 window with depth, an
 * orthographic view of the unit cube (kept square whatever the window's shape), display() =
 * clear, display_model(), swap; ESC quits, any other key goes to keyboard_model(). An example
 * that has no init_model or keyboard_model simply lacks it (weak symbols). */
#include <GL/glut.h>
#include <stdlib.h>

void display_model(void);
void init_model(void) __attribute__((weak));
void keyboard_model(unsigned char key, int x, int y) __attribute__((weak));

static void lecture_display(void) {
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  display_model();
  glutSwapBuffers();
}

static void lecture_reshape(int w, int h) {
  glViewport(0, 0, (GLsizei) w, (GLsizei) h);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  if (w <= h)
    glOrtho(-1.0, 1.0, -1.0 * (GLfloat) h / (GLfloat) w, 1.0 * (GLfloat) h / (GLfloat) w, -10.0, 10.0);
  else
    glOrtho(-1.0 * (GLfloat) w / (GLfloat) h, 1.0 * (GLfloat) w / (GLfloat) h, -1.0, 1.0, -10.0, 10.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

static void lecture_keyboard(unsigned char key, int x, int y) {
  if (key == 27) exit(0);
  if (keyboard_model) keyboard_model(key, x, y);
}

int main(int argc, char** argv) {
  glutInit(&argc, argv);
  glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
  glutInitWindowSize(128, 128);
  glutInitWindowPosition(100, 100);
  glutCreateWindow(argv[0]);
  glClearColor(0.0, 0.0, 0.0, 0.0);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_DEPTH_TEST);
  if (init_model) init_model();
  glutDisplayFunc(lecture_display);
  glutReshapeFunc(lecture_reshape);
  glutKeyboardFunc(lecture_keyboard);
  glutMainLoop();
  return 0;
}
