/* The lecture's example #1, light.c, as its slides give it (OCR errors of the seed mended, nothing
 * else; the framework it runs in is lecture_main.h). */
#include "lecture_main.h"

void display_model() {
/* Colors to use */

GLfloat mat_specular[] = { 1.0, 1.0, 1.0, 1.0 };
GLfloat mat_shininess[] = { 50.0 };
GLfloat light_position[] = { 1.0, 1.0, 1.0, 0.0 };

/* Not needed, already in main.c
glClearColor (0.0, 0.0, 0.0, 0.0);
glShadeModel (GL_SMOOTH);*/

/* Initialize material property, light source, lighting model */
glMaterialfv(GL_FRONT, GL_SPECULAR, mat_specular);
glMaterialfv(GL_FRONT, GL_SHININESS, mat_shininess);
glLightfv(GL_LIGHT0, GL_POSITION, light_position);

/* Enable light, normal rescale */
glEnable(GL_RESCALE_NORMAL);
glEnable(GL_LIGHTING);
glEnable(GL_LIGHT0);
glEnable(GL_DEPTH_TEST);

/* Draw something */
glutSolidSphere ( 0.8, 20, 32);

/* Disable light, normal rescale */
glDisable(GL_LIGHTING);
glDisable(GL_LIGHT0);
glDisable(GL_RESCALE_NORMAL);

}
