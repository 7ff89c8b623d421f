/* A GLUT program in the pattern of the Red Book's colormat.c, written for the known reference
 * defect color-material-enable-keeps-pending-material: init sets a 0.5 grey diffuse material,
 * then glColorMaterial(GL_FRONT, GL_DIFFUSE) and glEnable(GL_COLOR_MATERIAL), with no glColor.
 * GL 2.1 section 2.14.3 lights the first frame's sphere with the current colour, white; Mesa
 * lights it 0.5 grey. Each left click raises the red of the colour the program keeps and sends it
 * with glColor4fv: from the first click on, the material follows the colour in both. The right
 * button sends the colour unchanged (glColor4fv of the colour GL already has), which in Mesa
 * changes nothing while the stale grey is still in place (color_material_enable_program.events). */
#include <GL/glut.h>
#include <stdlib.h>

static GLfloat color[4] = { 1.0f, 1.0f, 1.0f, 1.0f };

static void init(void) {
  GLfloat grey[] = { 0.5f, 0.5f, 0.5f, 1.0f };
  GLfloat specular[] = { 1.0f, 1.0f, 1.0f, 1.0f };
  GLfloat light_position[] = { 1.0f, 1.0f, 1.0f, 0.0f };
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_DEPTH_TEST);
  glMaterialfv(GL_FRONT, GL_DIFFUSE, grey);
  glMaterialfv(GL_FRONT, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT, GL_SHININESS, 25.0f);
  glLightfv(GL_LIGHT0, GL_POSITION, light_position);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glColorMaterial(GL_FRONT, GL_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
}

static void display(void) {
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glutSolidSphere(1.0, 20, 16);
  glFlush();
}

static void reshape(int w, int h) {
  glViewport(0, 0, w, h);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(-1.5, 1.5, -1.5 * h / w, 1.5 * h / w, -10.0, 10.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

static void mouse(int button, int state, int x, int y) {
  (void) x;
  (void) y;
  if (state != GLUT_DOWN) return;
  if (button == GLUT_LEFT_BUTTON) {
    color[0] -= 0.25f;
    if (color[0] < 0.0f) color[0] = 1.0f;
  }
  glColor4fv(color);
  glutPostRedisplay();
}

static void keyboard(unsigned char key, int x, int y) {
  (void) x;
  (void) y;
  if (key == 27) exit(0);
}

int main(int argc, char** argv) {
  glutInit(&argc, argv);
  glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
  glutInitWindowSize(96, 96);
  glutCreateWindow(argv[0]);
  init();
  glutDisplayFunc(display);
  glutReshapeFunc(reshape);
  glutMouseFunc(mouse);
  glutKeyboardFunc(keyboard);
  glutMainLoop();
  return 0;
}
