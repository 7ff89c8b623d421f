/* The lecture's example #2, movelight.c, as its slides give it (OCR errors of the seed mended,
 * nothing else; the framework it runs in is lecture_main.h). The key the slides' switch handles
 * is garbled in the OCR ("case 'I"); 'l' and 'L' are read here. */
#include "lecture_main.h"

static int spin = 0;

void keyboard_model( unsigned char key, int x, int y){
  switch (key) {
  /* update spin */
  case 'l':
  case 'L':
    spin = (spin + 30) % 360;
    glutPostRedisplay();
    break ;
  default:
    break ;
  }
}

void display_model() {
GLfloat position[] = { 0.0, 0.0, 1.5, 1.0 };

/* enable light and lighting model and normal scaling
*/
glEnable(GL_RESCALE_NORMAL);
glEnable(GL_LIGHTING);
glEnable(GL_LIGHT0);

/* Save current matrix, rotate with spin variable, set light,
draw marker (with light disabled), reload old matrix */
glPushMatrix ();
glRotated ((GLdouble) spin, 1.0, 0.0, 0.0);
glLightfv (GL_LIGHT0, GL_POSITION, position);

glTranslated (position[0], position[1], position[2]);
glDisable (GL_LIGHTING);
glColor3f ( 0.0, 1.0, 1.0);

glutWireCube ( 0.1);
glEnable (GL_LIGHTING);
glPopMatrix ();

/* Draw something */
glutSolidTorus ( 0.2, 0.70, 16, 32);

/* disable light and lighting model and normal scaling */
glDisable (GL_LIGHTING);
glDisable(GL_LIGHT0);
glDisable(GL_RESCALE_NORMAL);

}
